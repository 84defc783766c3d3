"""The Python binding's overhead over the same C++ calls (issue 18's targets: <= 5 % for reconstruct on
the demo scene, <= 20 us per ask call over 1,000 calls).

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/bench_binding.py [--repeats 3]

The demo scene is `make demo`'s sample (synth seed 7, 4-5 objects, 640x480). Prints one JSON document.
"""

import argparse
import json
import statistics
import tempfile
import time

import spatialpin as sp
from spatialpin import _native

QUESTION = "How far apart are object 1 and object 2?"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="reconstructions per side (the median is kept)")
    parser.add_argument("--calls", type=int, default=1000, help="ask calls per round")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        sp.synth(f"{tmp}/sample", 1, 7, min_objects=4, max_objects=5)
        frame = f"{tmp}/sample/scene_0000"
        py_s, cpp_s = [], []
        for _ in range(args.repeats):  # interleaved, so a busy machine weighs on both sides alike
            start = time.perf_counter()
            scene = sp.reconstruct(sp.Frame.load(frame))
            py_s.append(time.perf_counter() - start)
            cpp_s.append(_native._cpp_reconstruct_seconds(frame))
        py_r, cpp_r = statistics.median(py_s), statistics.median(cpp_s)

        ask_py, ask_cpp = [], []
        for _ in range(5):
            start = time.perf_counter()
            for _ in range(args.calls):
                sp.ask(scene, QUESTION)
            ask_py.append(time.perf_counter() - start)
            ask_cpp.append(_native._cpp_ask_seconds(scene, QUESTION, args.calls))
        py_a, cpp_a = min(ask_py), min(ask_cpp)
    print(json.dumps({
        "reconstruct": {"python_s": py_r, "cpp_s": cpp_r, "overhead_pct": 100 * (py_r - cpp_r) / cpp_r,
                        "repeats": args.repeats},
        "ask": {"calls": args.calls, "python_s": py_a, "cpp_s": cpp_a,
                "cpp_us_per_call": 1e6 * cpp_a / args.calls,
                "overhead_us_per_call": 1e6 * (py_a - cpp_a) / args.calls},
    }, indent=2))


if __name__ == "__main__":
    main()
