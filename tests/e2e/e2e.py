"""Shared helpers of the end-to-end CLI tests: run hands, parse its JSON, count checks.
Each test file: `python3 tests/e2e/test_x.py PATH/TO/hands`, exit 0 when every check holds."""
import json
import os
import subprocess
import sys

EXE = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.environ.get('HANDS_EXE', 'hands')
SOURCE = os.environ.get('HANDS_SOURCE_DIR', os.path.join(os.path.dirname(__file__), '..', '..'))
_passed = 0
_failed = 0


def run(*args, timeout=120, input=None, cwd=None, env=None):
    """Runs hands with args (in the folder cwd, with the variables env added to the environment,
    when given); returns (exit code, stdout, stderr)."""
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=timeout,
                       input=input, cwd=cwd, env=dict(os.environ, **env) if env else None)
    return p.returncode, p.stdout, p.stderr


def js(*args, **kw):
    """Runs hands with args and --json; returns the parsed object, or raises on failure."""
    rc, out, err = run(*args, '--json', **kw)
    if rc != 0:
        raise AssertionError(f'hands {" ".join(map(str, args))} exited {rc}: {err.strip()[:300]}')
    return json.loads(out)


def check(cond, what):
    global _passed, _failed
    if cond:
        _passed += 1
    else:
        _failed += 1
        print(f'FAIL: {what}')


def finish():
    print(f'{_passed} passed, {_failed} failed')
    sys.exit(1 if _failed else 0)
