#!/usr/bin/env python3
"""docs/nodes.md against the code (scripts/node_reference.py): the committed page and the
README's node table are what the generator writes now; every parameter the nodes' sources read
has its line, found by a reading of the sources simpler than the generator's (so a call form
the generator misses fails here);
and on a copy of the tree, a parameter read by the agent but missing from its registry stops
the generator, and one added to both makes the committed page out of date."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GEN = os.path.join(ROOT, "scripts", "node_reference.py")
PAGE = os.path.join(ROOT, "docs", "nodes.md")
SOURCES = {"prospec_agent": ["src/ros/agent_node_options.cpp", "src/ros/agent_node.cpp"],
           "mujoco_sim": ["src/ros/sim_node.cpp"],
           "observation_assembler": ["src/ros/observation_assembler_node.cpp"]}
# Every file the generator reads: the made-up tree needs them all.
COPIED = ["src/ros", "include/prospec", "config/agent.yaml", "config/robot", "launch", "cfg",
          "srv", "docs/nodes.md"]


def run(*args):
    return subprocess.run([sys.executable, GEN, *args], capture_output=True, text=True)


def read_params(path):
    """Names in any call that reads a parameter: the first string literal of a call named
    *param*, *_list or getParam, and the launch conveniences' {"name", "key"} pairs."""
    with open(os.path.join(ROOT, path)) as f:
        code = re.sub(r"//[^\n]*", "", f.read())
    names = set(re.findall(r'\w*(?:param|Param|_list)\w*(?:<[\w:]+>)?\(\s*(?:\w+,\s*)?"(\w+)"',
                           code))
    names |= set(re.findall(r'\{"(\w+)", "[\w.]+"\},', code))
    return names


def section(page, node):
    start = page.index(f"## {node}\n")
    end = page.find("\n## ", start + 1)
    return page[start:end if end > 0 else len(page)]


def main():
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if not ok:
            failures.append(what)

    r = run("--check", PAGE, os.path.join(ROOT, "README.md"))
    check(r.returncode == 0, f"docs/nodes.md and the README's node table are the generator's "
                             f"output {r.stderr.strip()}")
    with open(PAGE) as f:
        page = f.read()
    for node, sources in SOURCES.items():
        text = section(page, node)
        names = set().union(*(read_params(s) for s in sources))
        names -= {"simulators"} if node != "prospec_agent" else set()
        missing = sorted(n for n in names if f"| `{n}` |" not in text and f"| `~{n}` |" not in text)
        check(len(names) > 10 and not missing,
              f"{node}: {len(names)} parameters read, each has its line (missing: {missing})")
    for name in ("save_checkpoint", "load_checkpoint", "set_planner_params",
                 "get_planner_params", "pause_learning"):
        check(f"| `~{name}` |" in section(page, "prospec_agent"), f"service ~{name} listed")

    with tempfile.TemporaryDirectory() as tmp:
        for p in COPIED:
            src, dst = os.path.join(ROOT, p), os.path.join(tmp, p)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            (shutil.copytree if os.path.isdir(src) else shutil.copyfile)(src, dst)
        options = os.path.join(tmp, "src/ros/agent_node_options.cpp")
        with open(options) as f:
            code = f.read()
        marker = "  o.stream_timeout = "
        assert marker in code
        with open(options, "w") as f:
            f.write(code.replace(marker, '  o.markers_every = checked_param(nh, "made_up_rate", 1, 1);\n'
                                 + marker, 1))
        r = run("--root", tmp, "--check", os.path.join(tmp, "docs/nodes.md"))
        check(r.returncode == 1 and "made_up_rate" in r.stderr and "agent_node_params" in r.stderr,
              f"read but not in the registry: the generator says so {r.stderr.strip()!r}")
        registry = os.path.join(tmp, "src/ros/agent_node_params.cpp")
        with open(registry) as f:
            table = f.read()
        with open(registry, "w") as f:
            f.write(table.replace('      {"stream_timeout"',
                                  '      {"made_up_rate", "a rate made up by the test"},\n'
                                  '      {"stream_timeout"', 1))
        r = run("--root", tmp, "--check", os.path.join(tmp, "docs/nodes.md"))
        check(r.returncode == 1 and "made_up_rate" in r.stderr,
              f"in the code and the registry, not on the page: --check fails {r.stderr.strip()!r}")
        r = run("--root", tmp)
        check(r.returncode == 0 and "| `made_up_rate` | int | - | 1 | >= 1 |" in r.stdout,
              "the generated page has its line (type, no launch default, code default, range)")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
