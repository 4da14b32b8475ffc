#!/usr/bin/env python3
"""The layout rules of the code base, checked in CI:

* no import cycle between the files of one crate (a `use crate::a` or `use super::a` is an
  edge from the file to the file of module `a`);
* no Rust source file over MAX_LINES lines;
* in the core library, no module imports one of a layer above it (LAYERS: the paper's concepts,
  data flowing one way: geometry, guaranteed Voronoi, sets and design, MPC and agent, plants,
  the protocol, the simulation).

Exits 1 naming every cycle and every long file, 0 otherwise.
"""
import os
import re
import sys

MAX_LINES = 450
CRATES = ["crates/gvdeploy/src", "crates/gvdeploy-scenario/src", "crates/gvdeploy-ros2/src", "crates/gvdeploy-mcap/src", "crates/gvdeploy-foxglove/src", "crates/gvdeploy-cli/src", "crates/gvdeploy-zenoh/src", "crates/gvdeploy-fleet/src"]
TEST_DIRS = ["crates/gvdeploy/tests", "crates/gvdeploy-cli/tests", "crates/gvdeploy/benches"]
CORE = "crates/gvdeploy/src"
LAYERS = [
    ["rng", "blas", "serde_by_name"],
    ["geometry"],
    ["voronoi", "chebyshev", "sets", "riccati", "qp", "density"],
    ["design"],
    ["mpc"],
    ["agent"],
    ["plant"],
    ["protocol"],
    ["sim"],
    ["error"],
]
PATH = re.compile(r"\b(crate|super)::((?:[a-z_][a-z0-9_]*::)*)([A-Za-z_][A-Za-z0-9_]*|\{)")


def module_file(root, parts):
    """The file of the longest prefix of `parts` that is a module."""
    for k in range(len(parts), 0, -1):
        base = os.path.join(root, *parts[:k])
        for candidate in (base + ".rs", os.path.join(base, "mod.rs")):
            if os.path.exists(candidate):
                return candidate
    return None


def module_path(root, path):
    rel = os.path.relpath(path, root)[:-3].split(os.sep)
    if rel[-1] == "mod":
        rel = rel[:-1]
    if rel in (["lib"], ["main"]):
        rel = []
    return rel


def edges(root):
    files = [os.path.join(d, f) for d, _, fs in os.walk(root) for f in fs if f.endswith(".rs")]
    graph = {f: set() for f in files}
    for f in files:
        here = module_path(root, f)
        parent = here[:-1]
        code = re.sub(r"//.*", "", open(f, encoding="utf-8").read())
        for m in PATH.finditer(code):
            kind, path, last = m.groups()
            parts = [p for p in path.split("::") if p]
            if last != "{" and last[0].islower():
                parts.append(last)
            full = parts if kind == "crate" else parent + parts
            target = module_file(root, full) if full else None
            if target and target != f:
                graph[f].add(target)
    return graph


def cycles(graph):
    found, done = [], set()

    def visit(node, path):
        for nxt in sorted(graph[node]):
            if nxt in path:
                found.append(path[path.index(nxt):] + [nxt])
            elif nxt not in done:
                done.add(nxt)
                visit(nxt, path + [nxt])

    for node in sorted(graph):
        if node not in done:
            done.add(node)
            visit(node, [node])
    return found


def layer_of(root, path):
    """The layer of the top-level module of a file of the core, None for lib.rs."""
    top = module_path(root, path)[:1]
    for i, names in enumerate(LAYERS):
        if top and top[0] in names:
            return i, top[0]
    return None


def upward(root, graph):
    """Imports of a module from one of a layer above it."""
    found = []
    for f, targets in sorted(graph.items()):
        here = layer_of(root, f)
        if here is None:
            continue
        for t in sorted(targets):
            there = layer_of(root, t)
            if there is not None and there[0] > here[0]:
                found.append(f"{os.path.relpath(f, root)} ({here[1]}) imports {there[1]}, a layer above it")
    return found


def main():
    problems = []
    unknown = [m for m in os.listdir(CORE) if m.endswith(".rs") and m[:-3] not in sum(LAYERS, []) + ["lib"]]
    unknown += [m for m in os.listdir(CORE) if os.path.isdir(os.path.join(CORE, m)) and m not in sum(LAYERS, [])]
    problems += [f"{CORE}/{m}: a module of no layer (add it to LAYERS)" for m in unknown]
    problems += ["layers: " + u for u in upward(CORE, edges(CORE))]
    for root in CRATES:
        for cycle in cycles(edges(root)):
            problems.append("import cycle: " + " -> ".join(os.path.relpath(c, root) for c in cycle))
    for d in CRATES + TEST_DIRS:
        for dirpath, _, fs in os.walk(d):
            for f in fs:
                if f.endswith(".rs"):
                    p = os.path.join(dirpath, f)
                    n = sum(1 for _ in open(p, encoding="utf-8"))
                    if n > MAX_LINES:
                        problems.append(f"{p}: {n} lines (at most {MAX_LINES})")
    for p in problems:
        print(p)
    print(f"layout: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
