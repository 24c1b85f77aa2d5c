// The Khronos glTF validator on one file: prints its report's counts and messages as JSON,
// exits 1 when it reports an error.
import { readFileSync } from 'node:fs';
import validator from 'gltf-validator';

const path = process.argv[2];
const report = await validator.validateBytes(new Uint8Array(readFileSync(path)), { uri: path, maxIssues: 200 });
const issues = report.issues;
const out = {
  errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos, hints: issues.numHints,
  messages: issues.messages.map((m) => ({ code: m.code, severity: m.severity, pointer: m.pointer, message: m.message })),
  info: report.info,
};
console.log(JSON.stringify(out));
process.exit(issues.numErrors ? 1 : 0);
