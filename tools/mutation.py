"""The mutation pass of issues 10 and 24, with mutmut 3 (``pip install "mutmut>=3.10,<3.11"``).

    python tools/mutation.py generate          # mutants of physics, parameters, dynamics, analysis, report, io
    python tools/mutation.py sample            # a stratified random sample -> mutants/sample.txt
    python tools/mutation.py run [NAMES | @FILE]
    python tools/mutation.py score [@FILE]     # killed / tested per module and per layer
    python tools/mutation.py survivors [@FILE] # the mutants no test caught (survived or reached by none)

The configuration is ``[tool.mutmut]`` of pyproject.toml. Two corrections to mutmut's
defaults, both measured on this code base:

* each mutated function is given every test of each test file that reached it: mutmut
  credits the work of a module-scoped fixture to the first test that built it only, so the
  file's other tests, which assert on the fixture, would never run against the mutant;
* each mutant runs in a process forked from a server that has only imported the modules
  (``process_isolation = "forkserver"``): forked from mutmut's main process, a worker
  inherits the ``functools.cache`` of ``phase_tables`` and ``switching_pulses`` filled by
  the stats run, and the mutated code behind them never runs (false survivors).

Run from the repository root; mutmut works in ./mutants (not committed).
"""

from __future__ import annotations

import collections
import glob
import json
import random
import sys
from pathlib import Path

#: Sampling rates per layer, for 100-200 mutants in each (a score within about 3 % at 90 %)
#: and the whole sample within an hour on two cores; every module gives at least MINIMUM.
RATES = {"report": 0.03, "analysis": 0.05, "physics": 0.03, "dynamics": 0.08, "io": 0.08, "parameters": 0.2}
MINIMUM = 4
SEED = 20261216


def _results() -> dict[str, dict[str, int | None]]:
    """module -> mutant -> exit code (None: not run yet), from mutmut's files."""
    out = {}
    for meta in sorted(glob.glob("mutants/src/**/*.py.meta", recursive=True)):
        module = meta.removeprefix("mutants/src/").removesuffix(".py.meta").replace("/", ".")
        out[module] = json.loads(Path(meta).read_text())["exit_code_by_key"]
    return out


def _names(args: list[str]) -> list[str]:
    if len(args) == 1 and args[0].startswith("@"):
        return Path(args[0][1:]).read_text().split()
    return args


def sample() -> None:
    rng = random.Random(SEED)
    names = []
    for module, codes in _results().items():
        keys = sorted(codes)
        names += rng.sample(keys, min(len(keys), max(MINIMUM, round(RATES[module.split(".")[1]] * len(keys)))))
    Path("mutants/sample.txt").write_text("\n".join(names) + "\n")
    print(f"{len(names)} mutants in mutants/sample.txt")


def _outcome(code: int | None) -> str:
    """mutmut's exit code as an outcome: 0 survived, 33 no test reached the function."""
    return "not run" if code is None else "survived" if code == 0 else "no tests" if code == 33 else "killed"


def survivors(args: list[str]) -> None:
    chosen = set(_names(args)) if args else None
    for codes in _results().values():
        for name, code in sorted(codes.items()):
            if (chosen is None or name in chosen) and _outcome(code) in ("survived", "no tests"):
                print(f"{_outcome(code):9s} {name}")


def score(args: list[str]) -> None:
    chosen = set(_names(args)) if args else None
    layers: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    for module, codes in _results().items():
        c = collections.Counter(_outcome(code) for name, code in codes.items() if chosen is None or name in chosen)
        tested = c["killed"] + c["survived"] + c["no tests"]
        if tested:
            print(f"{module:40s} {c['killed']:4d} / {tested:4d}  {100 * c['killed'] / tested:5.1f} %"
                  + (f"  ({c['not run']} not run)" if c["not run"] else ""))
        layers[module.split(".")[1]].update(c)
    for layer, c in layers.items():
        tested = c["killed"] + c["survived"] + c["no tests"]
        if tested:
            print(f"{layer:40s} {c['killed']:4d} / {tested:4d}  {100 * c['killed'] / tested:5.1f} %")


def _by_file(run_stats_collection):
    """mutmut's stats collection, then every function given all tests of the files that reached it."""
    import mutmut.__main__ as m
    from mutmut.state import state

    def collect(runner, *args, **kwargs):
        result = run_stats_collection(runner, *args, **kwargs)
        tests = state().tests_by_mangled_function_name
        by_file = collections.defaultdict(set)
        for name in [t for names in tests.values() for t in names] + list(state().duration_by_test):
            by_file[name.split("::")[0]].add(name)
        for function, names in tests.items():
            tests[function] = set().union(*(by_file[n.split("::")[0]] for n in names)) if names else set()
        m.save_stats()
        return result

    return collect


def main(argv: list[str]) -> None:
    import mutmut.__main__ as m

    command, args = (argv[0], argv[1:]) if argv else ("", [])
    if command == "sample":
        sample()
    elif command == "score":
        score(args)
    elif command == "survivors":
        survivors(args)
    elif command in ("generate", "run"):
        m.run_stats_collection = _by_file(m.run_stats_collection)
        names = _names(args) if command == "run" else ["geardyn.physics.errors.*"]
        sys.argv = ["mutmut", "run", "--max-children", "2", *names]
        m.cli()
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
