#!/usr/bin/python3.11
"""Fuzz suite of strata._core: malformed input for every binding entry point, each
case in its own forked child with a deadline.

Verdicts: PASS when the case raises a Python exception with a message, or renders and
every pass it reads back is finite. UNCLEAR when the message is pybind11's generic
argument-conversion error for an input of the right type (an integer out of range): it
names no field. FAIL on a signal (crash), the deadline (hang), a non-finite pass, a
bare "std::bad_alloc", an empty message, an exception no binding should raise, a
sanitizer report, or a broken promise checked by the case (e.g. wait() ignoring its
timeout). Cases listed in known_failures.py are expected to fail for now: they do not
fail the suite, and one that passes is reported for removal from the list.

Run through ctest (fuzz_bindings), or by hand:
  STRATA_CORE_MODULE=<build>/addon/strata/_core.cpython-311-x86_64-linux-gnu.so \\
      /usr/bin/python3.11 tests/fuzz/fuzz_bindings.py [--filter REGEX] [--verbose]
"""
import os

# Before numpy loads: a forked child cannot use a BLAS thread pool started in its parent.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import collections
import dataclasses
import importlib.util
import json
import re
import resource
import signal
import sys
import tempfile
import time
import warnings

import cases_geometry
import cases_graphs
import cases_lights_camera
import cases_passes
import cases_random
import cases_session
import cases_shading
from fuzz_support import Violation
from known_failures import KNOWN_FAILURES, KNOWN_SANITIZER_FAILURES

CASE_MODULES = (cases_geometry, cases_lights_camera, cases_shading, cases_graphs, cases_passes, cases_session,
                cases_random)
# Exceptions the bindings raise on purpose (pybind11 maps std::bad_alloc to MemoryError,
# std::exception to RuntimeError); any other type means a bug in a binding or a case.
REFUSALS = (ValueError, TypeError, IndexError, OverflowError, MemoryError, RuntimeError)
GENERIC_MESSAGES = ("incompatible function arguments", "incompatible constructor arguments",
                    "Unable to cast Python instance")
SANITIZER_MARKERS = ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "ERROR: UndefinedBehaviorSanitizer",
                     "runtime error:")
# Python's own complaints about a call, which no binding raises: a bug in a case.
PYTHON_CALL_ERROR = re.compile(r"\(\) (got multiple values for|missing \d+ required|got an unexpected keyword|"
                               r"takes \d+ positional argument)")
MESSAGE_LIMIT = 400
# A child may use this much address space in the plain build: a runaway allocation fails
# as std::bad_alloc instead of swapping the shared machine to death.
ADDRESS_SPACE_LIMIT = 16 << 30


def load_core():
    path = os.environ.get("STRATA_CORE_MODULE")
    if not path or not os.path.isfile(path):
        sys.exit(f"STRATA_CORE_MODULE={path!r} is not the built extension: run through ctest, or set it "
                 "to <build>/addon/strata/_core.cpython-311-x86_64-linux-gnu.so")
    spec = importlib.util.spec_from_file_location("strata._core", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def all_cases():
    cases = [c for module in CASE_MODULES for c in module.cases()]
    names = collections.Counter(c.name for c in cases)
    duplicates = [name for name, count in names.items() if count > 1]
    if duplicates:
        sys.exit(f"duplicate case names: {duplicates[:10]}")
    return cases


# ---- one case in a child ----------------------------------------------------------------


def attempt(case, core):
    """Runs the case; returns what happened as a small JSON-able dict, and the exception
    if it raised one. The exception keeps the case's frames (and sessions) alive, so
    the outcome can be sent before their destructors run: a crash or hang there is then
    reported with what the case saw."""
    try:
        case.run(core)
    except Violation as error:
        return {"kind": "violation", "type": type(error).__name__, "message": shorten(str(error))}, error
    except BaseException as error:  # noqa: B036 - every escape is a verdict
        return {"kind": "raised", "type": type(error).__name__, "message": shorten(str(error))}, error
    return {"kind": "returned"}, None


def shorten(message):
    return message if len(message) <= MESSAGE_LIMIT else message[:MESSAGE_LIMIT] + f"... ({len(message)} chars)"


def child_main(case, core, result_fd, log_fd, limit_memory):
    """The forked child: output into the case's log, the outcome into the pipe, then out
    without Python's shutdown (which would run the parent's atexit handlers)."""
    os.dup2(log_fd, 1)
    os.dup2(log_fd, 2)
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # crashes are expected: no core files
    if limit_memory:
        resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE_LIMIT, ADDRESS_SPACE_LIMIT))
    outcome, error = attempt(case, core)
    os.write(result_fd, json.dumps(outcome).encode())
    del error
    os._exit(0)


# ---- the parent --------------------------------------------------------------------------


@dataclasses.dataclass
class Running:
    case: object
    pid: int
    result_fd: int
    log: object
    started: float


@dataclasses.dataclass
class Verdict:
    name: str
    status: str  # pass, unclear, fail; for a listed known failure: known or fixed
    detail: str
    seconds: float


def start(case, core, limit_memory):
    read_fd, write_fd = os.pipe()
    log = tempfile.TemporaryFile()
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        os.close(read_fd)
        try:
            child_main(case, core, write_fd, log.fileno(), limit_memory)
        finally:
            os._exit(70)
    os.close(write_fd)
    return Running(case, pid, read_fd, log, time.monotonic())


def read_all(fd):
    chunks = []
    while chunk := os.read(fd, 65536):
        chunks.append(chunk)
    os.close(fd)
    return b"".join(chunks)


def log_excerpt(log, lines=6):
    """The lines of the child's output that say what went wrong: a sanitizer report's
    summary and first frames in project code, or else its last lines."""
    log.seek(0)
    text = log.read().decode(errors="replace")
    log.close()
    report = sanitizer_excerpt(text) or assertion_excerpt(text)
    if report:
        return report
    tail = [line for line in text.splitlines() if line.strip()][-lines:]
    return " | ".join(line.strip() for line in tail)


def assertion_excerpt(text):
    """A failed assert() as "file:line: Assertion `...' failed." (its function signature left out)."""
    match = re.search(r"([\w./-]+:\d+): .*?(Assertion .*)", text)
    return f"{match.group(1)}: {match.group(2).strip()}" if match else ""


def sanitizer_excerpt(text):
    if not any(marker in text for marker in SANITIZER_MARKERS):
        return ""
    lines = text.splitlines()
    headline = next((line for line in lines if any(m in line for m in SANITIZER_MARKERS)), "")
    frames = [line.strip() for line in lines
              if re.match(r"\s+#\d+ ", line) and ("/engine/" in line or "/bindings/" in line)]
    summary = next((line for line in lines if line.startswith("SUMMARY:")), "")
    return " | ".join([headline.strip(), *frames[:4], summary])


def judge_outcome(case, outcome):
    """Status and detail of a case whose child exited normally with an outcome."""
    if outcome["kind"] == "returned":
        return "pass", ""
    message, type_name = outcome["message"], outcome["type"]
    if outcome["kind"] == "violation":
        return "fail", message
    if type_name not in {t.__name__ for t in REFUSALS} and not type_name.startswith("Unicode"):
        return "fail", f"unexpected {type_name}: {message}"
    if PYTHON_CALL_ERROR.search(message):
        return "fail", f"the case itself is broken: {type_name}: {message}"
    if not message.strip():
        return "fail", f"{type_name} without a message"
    if message.strip() == "std::bad_alloc":
        return "fail", f"{type_name}: bare std::bad_alloc"
    if any(g in message for g in GENERIC_MESSAGES) and not case.wrong_type:
        return "unclear", f"{type_name}: {message.splitlines()[0]}"
    return "pass", f"{type_name}: {message}"


def judge(running, status):
    """The verdict of a finished child from its exit status, outcome and log."""
    seconds = time.monotonic() - running.started
    payload = read_all(running.result_fd)
    excerpt = log_excerpt(running.log)
    name = running.case.name
    if os.WIFSIGNALED(status):
        crash = f"crashed with {signal.Signals(os.WTERMSIG(status)).name}{after_outcome(payload)}"
        return Verdict(name, "fail", f"{crash}: {excerpt}", seconds)
    if os.WEXITSTATUS(status) != 0 or not payload:
        return Verdict(name, "fail", f"exited with status {os.WEXITSTATUS(status)}: {excerpt}", seconds)
    if sanitizer_excerpt(excerpt):
        return Verdict(name, "fail", f"sanitizer report: {excerpt}", seconds)
    status_name, detail = judge_outcome(running.case, json.loads(payload))
    return Verdict(name, status_name, detail, seconds)


def after_outcome(payload):
    """ " after raising X: ..." when the child died cleaning up after an exception."""
    if not payload:
        return ""
    outcome = json.loads(payload)
    return f" after raising {outcome['type']}: {outcome['message']}" if outcome["kind"] != "returned" else ""


def timed_out(running, timeout):
    os.kill(running.pid, signal.SIGKILL)
    os.waitpid(running.pid, 0)
    payload = read_all(running.result_fd)
    excerpt = log_excerpt(running.log)
    detail = f"hung: killed after {timeout:g} s{after_outcome(payload)} {excerpt}".rstrip()
    return Verdict(running.case.name, "fail", detail, timeout)


def run_cases(cases, core, jobs, timeout, limit_memory):
    """Runs every case in its own child, `jobs` at a time; returns the verdicts in order."""
    pending = collections.deque(cases)
    running = {}
    verdicts = {}
    while pending or running:
        while pending and len(running) < jobs:
            child = start(pending.popleft(), core, limit_memory)
            running[child.pid] = child
        for pid, child in list(running.items()):
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                verdicts[child.case.name] = judge(child, status)
            elif time.monotonic() - child.started > timeout:
                verdicts[child.case.name] = timed_out(child, timeout)
            else:
                continue
            del running[pid]
        time.sleep(0.002)
    return [verdicts[c.name] for c in cases]


# ---- report ------------------------------------------------------------------------------


def apply_known_failures(verdicts, known):
    """A known failure that fails is 'known'; one that no longer fails is 'fixed'."""
    for verdict in verdicts:
        if verdict.name in known:
            verdict.status = "known" if verdict.status == "fail" else "fixed"
    return verdicts


def report(verdicts, known, seconds, strict_messages, verbose, stale):
    shown = {"fail", "unclear", "fixed"} | ({"known", "pass"} if verbose else set())
    for verdict in verdicts:
        if verdict.status in shown:
            print(f"{verdict.status.upper():8} {verdict.name}: {describe(verdict, known)}")
    for name in stale:
        print(f"STALE    {name}: listed in known_failures.py but no such case")
    counts = collections.Counter(v.status for v in verdicts)
    print(f"\nfuzz_bindings: {len(verdicts)} cases in {seconds:.0f} s: {counts['pass']} passed, "
          f"{counts['unclear']} unclear messages, {counts['known']} known failures, "
          f"{counts['fixed']} fixed (remove from known_failures.py), {counts['fail']} failed")
    slow = sorted(verdicts, key=lambda v: -v.seconds)[:5]
    print("slowest: " + ", ".join(f"{v.name} {v.seconds:.1f} s" for v in slow))
    failed = counts["fail"] + (counts["unclear"] if strict_messages else 0) + len(stale)
    return 1 if failed else 0


def describe(verdict, known):
    if verdict.status == "fixed":
        return f"no longer fails ({verdict.detail or 'passes'}); remove it from known_failures.py " \
               f"(was: {known[verdict.name]})"
    if verdict.status == "known":
        return f"{verdict.detail} [known: {known[verdict.name]}]"
    return verdict.detail


def parse_arguments():
    sanitized = os.environ.get("STRATA_FUZZ_SANITIZED", "") not in ("", "0")
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--filter", default="", help="run only cases whose name matches this regex")
    parser.add_argument("--jobs", type=int, default=int(os.environ.get("STRATA_FUZZ_JOBS", "2")))
    parser.add_argument("--timeout", type=float, default=float(os.environ.get("STRATA_FUZZ_TIMEOUT",
                                                                             "30" if sanitized else "10")),
                        help="seconds a case may take before it counts as a hang")
    parser.add_argument("--sanitized", action="store_true", default=sanitized,
                        help="the extension is built with sanitizers: skip the known failures (the plain "
                             "build tells when they are fixed) and the cases needing tens of GB "
                             "(default: $STRATA_FUZZ_SANITIZED)")
    parser.add_argument("--strict-messages", action="store_true",
                        default=os.environ.get("STRATA_FUZZ_STRICT_MESSAGES", "") not in ("", "0"),
                        help="unclear messages fail the suite too")
    parser.add_argument("--list", action="store_true", help="print the case names and exit")
    parser.add_argument("--verbose", action="store_true", help="print every verdict")
    return parser.parse_args()


def main():
    args = parse_arguments()
    warnings.simplefilter("ignore")  # numpy's cast warnings while building inputs
    selected = [c for c in all_cases() if re.search(args.filter, c.name)]
    if args.sanitized:
        selected = [c for c in selected if not c.big_memory and c.name not in KNOWN_FAILURES]
    if args.list:
        print("\n".join(c.name for c in selected))
        return 0
    listed = set(KNOWN_FAILURES) | set(KNOWN_SANITIZER_FAILURES)
    stale = [] if args.filter else sorted(listed - {c.name for c in all_cases()})
    known = KNOWN_SANITIZER_FAILURES if args.sanitized else KNOWN_FAILURES
    core = load_core()
    began = time.monotonic()
    verdicts = run_cases(selected, core, args.jobs, args.timeout, limit_memory=not args.sanitized)
    verdicts = apply_known_failures(verdicts, known)
    return report(verdicts, known, time.monotonic() - began, args.strict_messages, args.verbose, stale)


if __name__ == "__main__":
    sys.exit(main())
