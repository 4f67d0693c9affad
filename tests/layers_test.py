#!/usr/bin/env python3
"""The layers of docs/architecture.md, checked on the tree.

Every `#include "..."` and `#include <...>` line of each layer's sources and headers is resolved
to the layer it names, and a file that includes a layer it may not (one above its own, or a
sibling: rig and retarget, cli and python) fails, named as file:line with both layers. A quoted
include is resolved by its prefix (`base/`, `sequence/`, `retarget/`, `rig/`, `render/`,
`pipeline/`), else next to the including file, else in the folders whose headers other layers
reach by bare name (cli/, python/); one that resolves nowhere fails too, so that nothing slips
past unclassified.

    python3 tests/layers_test.py [--root DIR]   check a tree (default: this checkout)
    python3 tests/layers_test.py --self-test    check the checker on a tree with known faults

Includes not yet moved to their layer are listed, one `FILE "INCLUDE"` a line, in
tests/layers_allowed.txt: they are reported but pass, and an entry that no longer occurs fails
(remove it), so the list only shrinks.

Exit status: 0 when every include is allowed, 1 when one is not, 2 for bad usage.
"""

import argparse
import os
import re
import sys
import tempfile

# Where each layer lives (the first matching folder wins, so nested layers come first).
LAYER_FOLDERS = [
    ("retarget/base", "base"),
    ("retarget/sequence", "sequence"),
    ("retarget", "retarget"),
    ("rig", "rig"),
    ("render", "render"),
    ("cli/pipeline", "pipeline"),
    ("cli", "cli"),
    ("python", "python"),
]

# The include prefix of each library layer.
PREFIXES = {
    "base": "base",
    "sequence": "sequence",
    "retarget": "retarget",
    "rig": "rig",
    "render": "render",
    "pipeline": "pipeline",
}

# What each layer may include besides itself (docs/architecture.md, "Layers").
MAY_INCLUDE = {
    "base": set(),
    "sequence": {"base"},
    "retarget": {"sequence", "base"},
    "rig": {"sequence", "base"},
    "render": {"rig", "sequence", "base"},
    "pipeline": {"render", "rig", "retarget", "sequence", "base"},
    "cli": {"pipeline", "render", "rig", "retarget", "sequence", "base"},
    "python": {"pipeline", "render", "rig", "retarget", "sequence", "base"},
}

# System headers a layer must not include: (layer, header prefix, what it is).
FORBIDDEN_SYSTEM = []
for _layer in ("base", "sequence", "retarget", "rig"):
    for _prefix, _what in (("GL/", "GL"), ("EGL/", "EGL"), ("OpenImageIO/", "OpenImageIO"),
                           ("libav", "FFmpeg"), ("libsw", "FFmpeg"), ("cairo", "cairo")):
        FORBIDDEN_SYSTEM.append((_layer, _prefix, _what))
for _layer in ("base", "sequence", "retarget"):
    FORBIDDEN_SYSTEM.append((_layer, "OpenMesh/", "OpenMesh"))
    FORBIDDEN_SYSTEM.append((_layer, "tiny_gltf", "tinygltf"))
for _layer in ("base", "sequence", "retarget", "rig", "render", "pipeline"):
    FORBIDDEN_SYSTEM.append((_layer, "CLI/", "CLI11"))
    FORBIDDEN_SYSTEM.append((_layer, "pybind11/", "pybind11"))

# Folders whose headers are included by bare name from other folders (their targets export
# them as include directories).
BARE_NAME_FOLDERS = ["cli", "python"]

SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cc")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')


def layer_of_path(rel):
    """The layer of a path relative to the root (None: in no layer)."""
    rel = rel.replace(os.sep, "/")
    for folder, layer in LAYER_FOLDERS:
        if rel == folder or rel.startswith(folder + "/"):
            return layer
    return None


def layer_files(root):
    """Every source and header of every layer, as paths relative to root, sorted."""
    files = []
    for top in sorted({folder.split("/")[0] for folder, _ in LAYER_FOLDERS}):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames.sort()
            for name in sorted(filenames):
                if name.endswith(SOURCE_SUFFIXES):
                    files.append(os.path.relpath(os.path.join(dirpath, name), root))
    return files


def resolve(root, including, name):
    """The layer a quoted include names, or None when it resolves nowhere."""
    first = name.split("/")[0]
    if "/" in name:
        for layer, prefix in PREFIXES.items():
            if first == prefix:
                return layer
    beside = os.path.normpath(os.path.join(os.path.dirname(including), name))
    if os.path.isfile(os.path.join(root, beside)):
        return layer_of_path(beside)
    for folder in BARE_NAME_FOLDERS:
        if os.path.isfile(os.path.join(root, folder, name)):
            return layer_of_path(os.path.join(folder, name))
    return None


def check(root, allowed=None, used=None):
    """The problems of the tree at root, one line each: file:line: what is wrong. An include in
    `allowed` (a set of (file, include)) is left out and added to `used`."""
    problems = []
    for rel in layer_files(root):
        own = layer_of_path(rel)
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
        for number, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, name = m.group(1), m.group(2)
            where = "%s:%d" % (rel.replace(os.sep, "/"), number)
            if kind == "<":
                for layer, prefix, what in FORBIDDEN_SYSTEM:
                    if own == layer and name.startswith(prefix):
                        problems.append("%s: %s (layer %s) includes <%s>: %s is not for %s" %
                                        (where, rel, own, name, what, own))
                continue
            target = resolve(root, rel, name)
            if target is None:
                problems.append('%s: "%s" resolves to no layer (expected a prefix %s, a file '
                                "beside it or in %s)" %
                                (where, name, "/".join(sorted(PREFIXES.values())),
                                 ", ".join(f + "/" for f in BARE_NAME_FOLDERS)))
            elif target != own and target not in MAY_INCLUDE[own]:
                key = (rel.replace(os.sep, "/"), name)
                if allowed is not None and key in allowed:
                    used.add(key)
                    continue
                may = ", ".join(sorted(MAY_INCLUDE[own])) or "nothing else"
                problems.append('%s: layer %s includes "%s" of layer %s; %s may include %s' %
                                (where, own, name, target, own, may))
    return problems


# A tree with one fault of each kind, and the lines the checker must print for it.
FIXTURE = {
    "retarget/base/include/base/error.h": '#pragma once\n#include <string>\n',
    "retarget/sequence/src/csv.cpp": '#include "sequence/csv.h"\n#include "base/error.h"\n',
    "retarget/sequence/include/sequence/csv.h": '#pragma once\n#include "rig/rig.h"\n',
    "retarget/src/fit.cpp": '#include "retarget/fit.h"\n#include <OpenMesh/Core/Mesh/TriMesh.hh>\n',
    "rig/include/rig/bind.h": '#pragma once\n#include "sequence/sequence.h"\n'
                              '#include "retarget/sequence.h"\n',
    "rig/src/rig.cpp": '#include "rig/rig.h"\n#include "private.h"\n#include "nowhere.h"\n',
    "rig/src/private.h": "#pragma once\n",
    "render/src/clip.cpp": '// #include "pipeline/job.h" in a comment is not an include\n'
                           '#include "render/clip.h"\n#include "pipeline/job.h"\n',
    "cli/pipeline/src/stage.cpp": '#include "pipeline/stage.h"\n#include <CLI/CLI.hpp>\n'
                                  '#include "commands.h"\n',
    "cli/commands.h": '#pragma once\n#include "pipeline/job.h"\n#include "render/clip.h"\n',
    "python/module.cpp": '#include "bindings.h"\n#include "commands.h"\n',
    "python/bindings.h": '#pragma once\n#include "pipeline/job.h"\n',
}
FIXTURE_PROBLEMS = [
    'cli/pipeline/src/stage.cpp:2: cli/pipeline/src/stage.cpp (layer pipeline) includes '
    '<CLI/CLI.hpp>: CLI11 is not for pipeline',
    'cli/pipeline/src/stage.cpp:3: layer pipeline includes "commands.h" of layer cli; pipeline '
    'may include base, render, retarget, rig, sequence',
    'python/module.cpp:2: layer python includes "commands.h" of layer cli; python may include '
    'base, pipeline, render, retarget, rig, sequence',
    'render/src/clip.cpp:3: layer render includes "pipeline/job.h" of layer pipeline; render '
    'may include base, rig, sequence',
    'retarget/sequence/include/sequence/csv.h:2: layer sequence includes "rig/rig.h" of layer '
    'rig; sequence may include base',
    'retarget/src/fit.cpp:2: retarget/src/fit.cpp (layer retarget) includes '
    '<OpenMesh/Core/Mesh/TriMesh.hh>: OpenMesh is not for retarget',
    'rig/include/rig/bind.h:3: layer rig includes "retarget/sequence.h" of layer retarget; rig '
    'may include base, sequence',
    'rig/src/rig.cpp:3: "nowhere.h" resolves to no layer (expected a prefix '
    'base/pipeline/render/retarget/rig/sequence, a file beside it or in cli/, python/)',
]


def read_allowed(path):
    """The entries of an allowed list: {(file, include): line number}."""
    entries = {}
    if not os.path.isfile(path):
        return entries
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            m = re.match(r'^(\S+)\s+"([^"]+)"$', line)
            if not m:
                raise SystemExit('%s:%d: expected FILE "INCLUDE", found %r' % (path, number, line))
            entries[(m.group(1), m.group(2))] = number
    return entries


def run(root, allowed_path):
    """check() against the allowed list: (problems, stale entries included; allowed ones used)."""
    allowed = read_allowed(allowed_path)
    used = set()
    problems = check(root, set(allowed), used)
    for key in sorted(set(allowed) - used, key=lambda k: allowed[k]):
        problems.append('%s:%d: %s "%s" is allowed but no longer included: remove the entry' %
                        (os.path.relpath(allowed_path, root).replace(os.sep, "/"), allowed[key],
                         key[0], key[1]))
    return problems, used


def self_test():
    with tempfile.TemporaryDirectory() as root:
        for rel, text in FIXTURE.items():
            os.makedirs(os.path.join(root, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
                f.write(text)
        found = check(root)
        # An allowed include passes; an allowed one that is gone fails.
        allowed_path = os.path.join(root, "tests", "layers_allowed.txt")
        os.makedirs(os.path.dirname(allowed_path))
        with open(allowed_path, "w", encoding="utf-8") as f:
            f.write('# comment\npython/module.cpp "commands.h"  # not yet moved\n'
                    'python/gone.cpp "job.h"\n')
        found_allowed, used = run(root, allowed_path)
    expected_allowed = [p for p in FIXTURE_PROBLEMS if not p.startswith("python/module.cpp:2:")]
    expected_allowed.append('tests/layers_allowed.txt:3: python/gone.cpp "job.h" is allowed but '
                            "no longer included: remove the entry")
    ok = True
    for what, got, want in (("without an allowed list", found, FIXTURE_PROBLEMS),
                            ("with an allowed list", found_allowed, expected_allowed)):
        if got != want:
            ok = False
            print("layers self-test FAILED " + what)
            for line in got:
                print("  found:    " + line)
            for line in want:
                print("  expected: " + line)
    if ok and used == {("python/module.cpp", "commands.h")}:
        print("layers self-test: the checker finds the %d faults of the fixture and nothing else, "
              "passes an allowed include and fails a stale entry" % len(found))
        return 0
    if ok:
        print("layers self-test FAILED: used %r" % sorted(used))
    return 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(
        __file__))), help="the tree to check (default: this checkout)")
    parser.add_argument("--allowed", help="the allowed list (default: ROOT/tests/layers_allowed.txt)")
    parser.add_argument("--self-test", action="store_true",
                        help="check the checker on a fixture tree with known faults")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if not os.path.isdir(os.path.join(args.root, "retarget")):
        print("layers: %s is not a rigmap tree (no retarget/)" % args.root, file=sys.stderr)
        return 2
    allowed_path = args.allowed or os.path.join(args.root, "tests", "layers_allowed.txt")
    problems, used = run(args.root, allowed_path)
    for line in problems:
        print(line)
    if used:
        print("layers: %d include(s) still outside their layers, allowed by %s" %
              (len(used), os.path.relpath(allowed_path, args.root)))
    if problems:
        print("layers: %d include(s) against docs/architecture.md" % len(problems))
        return 1
    print("layers: %d files, every include within its layers" % len(layer_files(args.root)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
