#!/usr/bin/env python3
"""Holds the sources to DESIGN.md's module map.

Reads the table under "## Module map" in DESIGN.md (module | files | depends on | third-party) and
fails, naming file and line, when
  * a header or source of module M includes "itmnav/X/..." for an X that is neither M nor in M's
    "depends on" column;
  * it includes a third-party header (Eigen, GDAL, Embree, TBB, nlohmann-json, fmt, ...) that M's
    "third-party" column does not list;
  * src/CMakeLists.txt links itmnav_M (itmnav_module(M ...)) against an itmnav::X not in its row.
Usage: check_module_includes.py [REPO_ROOT]
"""
import pathlib
import re
import sys

# Third-party names used in the table -> include prefixes that belong to them.
THIRD_PARTY = {
    "Eigen": ("Eigen/",),
    "GDAL": ("gdal", "cpl_", "ogr_"),
    "Embree": ("embree3/",),
    "TBB": ("tbb/", "oneapi/tbb"),
    "nlohmann-json": ("nlohmann/",),
    "fmt": ("fmt/",),
    "SQLite": ("sqlite3.h",),
    "nanoflann": ("nanoflann",),
    "spdlog": ("spdlog/",),
}
ALL_PREFIXES = [(name, p) for name, ps in THIRD_PARTY.items() for p in ps]


def parse_table(design):
    lines = design.read_text().splitlines()
    try:
        start = next(i for i, l in enumerate(lines) if l.startswith("| module | files | depends on | third-party"))
    except StopIteration:
        sys.exit(f"{design}: no module table ('| module | files | depends on | third-party |') under '## Module map'")
    table = {}
    for n, line in enumerate(lines[start + 2:], start + 3):
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4:
            sys.exit(f"{design}:{n}: expected 4 columns, got {len(cells)}")
        name = re.fullmatch(r"`([a-z_]+)`", cells[0])
        if not name:
            sys.exit(f"{design}:{n}: module cell should be `name`, got {cells[0]!r}")
        split = lambda cell: {w.strip() for w in cell.split(",") if w.strip()}
        third = split(cells[3])
        for t in third:
            if t not in THIRD_PARTY:
                sys.exit(f"{design}:{n}: unknown third-party library {t!r} (known: {', '.join(THIRD_PARTY)})")
        table[name.group(1)] = (split(cells[2]), third)
    for m, (deps, _) in table.items():
        for d in deps:
            if d not in table:
                sys.exit(f"{design}: module {m} depends on {d!r}, which is not in the table")
    return table


def module_files(root, module):
    for base in (root / "include" / "itmnav" / module, root / "src" / module):
        if base.is_dir():
            yield from sorted(p for p in base.rglob("*") if p.suffix in (".h", ".cpp"))


def check_includes(root, table):
    errors = []
    include_re = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
    for module, (deps, third) in table.items():
        allowed_modules = deps | {module}
        for path in module_files(root, module):
            for n, line in enumerate(path.read_text().splitlines(), 1):
                m = include_re.match(line)
                if not m:
                    continue
                header = m.group(2)
                rel = path.relative_to(root)
                if header.startswith("itmnav/"):
                    target = header.split("/")[1]
                    if target not in allowed_modules:
                        errors.append(f"{rel}:{n}: module {module} includes {header}, but {target} is not in its "
                                      f"'depends on' ({', '.join(sorted(deps)) or 'nothing'})")
                    continue
                for name, prefix in ALL_PREFIXES:
                    if header.startswith(prefix) and name not in third:
                        errors.append(f"{rel}:{n}: module {module} includes <{header}> ({name}), not in its "
                                      f"third-party column ({', '.join(sorted(third)) or 'none'})")
    return errors


def check_cmake(root, table):
    errors = []
    cmake = root / "src" / "CMakeLists.txt"
    text = cmake.read_text()
    seen = set()
    for m in re.finditer(r"itmnav_module\((\w+)(.*?)\)\n", text, re.S):
        module, body = m.group(1), m.group(2)
        line = text[:m.start()].count("\n") + 1
        seen.add(module)
        if module not in table:
            errors.append(f"{cmake.relative_to(root)}:{line}: module {module} is not in DESIGN.md's table")
            continue
        for dep in re.findall(r"itmnav::(\w+)", body):
            if dep not in table[module][0]:
                errors.append(f"{cmake.relative_to(root)}:{line}: itmnav_{module} links itmnav::{dep}, "
                              f"not in its 'depends on' in DESIGN.md")
    for module in table:
        if module not in seen:
            errors.append(f"{cmake.relative_to(root)}: DESIGN.md's module {module} has no itmnav_module({module} ...)")
    # Every source directory is a module of the table (a new one must be added to it).
    for d in sorted((root / "src").iterdir()):
        if d.is_dir() and d.name not in table:
            errors.append(f"src/{d.name}: a source directory that DESIGN.md's module table does not name")
    return errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[1])
    table = parse_table(root / "DESIGN.md")
    errors = check_includes(root, table) + check_cmake(root, table)
    for e in errors:
        print(e)
    if errors:
        print(f"{len(errors)} module-map violation(s)")
        return 1
    print(f"module map holds: {len(table)} modules")
    return 0


if __name__ == "__main__":
    sys.exit(main())
