#!/usr/bin/env python3
"""Sorts ThreadSanitizer reports (TSAN_OPTIONS=log_path=...) into ours and the system's.

Debian's roscpp, rosconsole, log4cxx, tf2 and boost are not built with TSAN, so their own
synchronisation (atomic reference counts, lock-free queues, memory they free and we reuse) is
invisible to it and yields reports that are not races in our code. A STACK is ours when its
first frame that is neither TSAN's interceptor nor inlined system-header code lies in this
repository's src/, include/ or test/ (generated message headers in the build tree are not ours),
or inside libtorch (only our threads use it). A data race is ours when the stacks of both of its
accesses are ours; a lock-order cycle when the stack of any of its lock acquisitions is (see
is_ours). Thread-creation and heap-allocation stacks do not count. Everything else is counted,
by library, as foreign.

  tsan_reports.py <log_path prefix> [--show-foreign] [--root DIR]   exit 1 if any is ours
"""
import glob
import re
import sys

ROOT = __file__.rsplit('/test/tsan/', 1)[0] + '/'
if '--root' in sys.argv:  # the checkout the logs were recorded in (test/tsan/samples: /work/main)
    ROOT = sys.argv[sys.argv.index('--root') + 1].rstrip('/') + '/'
OURS = tuple(ROOT + d for d in ('src/', 'include/', 'test/'))
FRAME = re.compile(r'#\d+ (.*?) (\S+?)(?::\d+)*(?::\d+)? \((\S+?)\+0x[0-9a-f]+\)$')


# Stacks of the racing accesses and of the lock acquisitions; not "Thread T1 created at" or
# "Location is heap block ... allocated at", which say where, not who races.
ACCESS = re.compile(r'^\s*((Previous )?(atomic )?(read|write)|Read|Write|Atomic|Mutex \S+ acquired'
                    r'|Mutex \S+ previously acquired)', re.IGNORECASE)


def stacks(report):
    """Yields the frames (function, file, module) of each access or lock stack in a report."""
    current, wanted = [], False
    for line in report.splitlines():
        m = FRAME.search(line.strip())
        if m:
            if wanted:
                current.append(m.groups())
            continue
        if current:
            yield current
            current = []
        wanted = bool(ACCESS.match(line))
    if current:
        yield current


def first_real_frame(stack):
    for function, path, module in stack:
        if 'libtsan' in module or '/sanitizer' in path or 'tsan_' in path:
            continue
        if path.startswith('/usr/include/'):
            continue  # inlined library code: the caller decides whose it is
        return function, path, module
    return None


# libtorch is used by our threads only (each runs it single-threaded): a report inside it is a
# race between our threads on a tensor or module, so it counts as ours.
OUR_LIBRARIES = ('libtorch', 'libc10')


def stack_is_ours(stack):
    frame = first_real_frame(stack)
    return bool(frame) and (frame[1].startswith(OURS) or frame[2].startswith(OUR_LIBRARIES))


def is_ours(report):
    """A lock-order cycle is ours if we take any of its locks (our lock held while a library
    takes its own, or the reverse, can deadlock for real). A data race is ours if both of its
    accesses are: when one side is inside an uninstrumented library, TSAN cannot see that
    library's synchronisation (e.g. roscpp dropping its last reference to a message buffer that
    ros::Publisher::publish, inlined into our code, released a moment before)."""
    all_stacks = list(stacks(report))
    mine = [stack_is_ours(s) for s in all_stacks]
    if 'lock-order-inversion' in report:
        return any(mine)
    return bool(mine) and all(mine)


def module_of(report):
    for stack in stacks(report):
        frame = first_real_frame(stack)
        if frame:
            return frame[2]
    return '?'


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    files = sorted(glob.glob(sys.argv[1] + '*'))
    ours, foreign = [], []
    for name in files:
        for report in open(name, errors='replace').read().split('==================\n'):
            if 'WARNING: ThreadSanitizer' not in report:
                continue
            (ours if is_ours(report) else foreign).append((name, report))
    print(f'tsan_reports: {len(files)} log files, {len(ours)} reports in our code, '
          f'{len(foreign)} inside uninstrumented system libraries')
    by_module = {}
    for _, report in foreign:
        by_module[module_of(report)] = by_module.get(module_of(report), 0) + 1
    for module, count in sorted(by_module.items(), key=lambda kv: -kv[1]):
        print(f'  foreign, first in {module}: {count}')
    for name, report in ours:
        print(f'--- ours: {name}\n{report}')
    if '--show-foreign' in sys.argv:
        for name, report in foreign:
            print(f'--- foreign: {name}\n{report[:1500]}')
    sys.exit(1 if ours else 0)


if __name__ == '__main__':
    main()
