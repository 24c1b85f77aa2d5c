"""End-to-end checks of the conventions every `hands` command shares: -h and --help print the
usage and exit 0, an unknown option exits 2 naming it, and the command list in the top-level
usage is the set of commands that answer."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e import check, finish, run  # noqa: E402

rc, out, err = run()
check(rc == 2 and 'usage: hands COMMAND' in out + err, 'no command: usage, exit 2')
listed = re.findall(r'^  ([a-z][a-z-]+) ', out + err, re.M)
check(len(listed) >= 8, f'the usage lists the commands: {listed}')
for name in listed:
    for flag in ['-h', '--help']:
        rc, out, err = run(name, flag)
        check(rc == 0 and 'usage' in out.lower() and err == '', f'{name} {flag}: exit {rc}, usage on stdout')
    rc, out, err = run(name, '--no-such-option')
    check(rc == 2 and "'--no-such-option'" in err, f'{name} --no-such-option: exit {rc}, {err.strip()[:80]}')
rc, out, err = run('bogus')
check(rc == 2 and "'bogus'" in err, 'unknown command: exit 2, named')
for flag in ['-h', '--help']:
    rc, out, err = run(flag)
    check(rc == 0 and 'usage: hands COMMAND' in out, f'hands {flag}')
rc, out, err = run('--version')
check(rc == 0 and re.match(r'hands \d+\.\d+\.\d+', out), f'--version: {out.strip()}')
finish()
