"""The Python governor step against the C++ one (docs/performance.md, docs/python.md).

The protocol of boomgov_bench_governor's BM_GovernorResetAndStep: for every governor step of the
governed paper run, reset to its (x, v) and step(x, r). Google Benchmark reports the CPU time per
pair averaged over a run; this prints the same (process CPU time of a round / pairs, median over
rounds), and the median wall time of a pair. The overhead of one Python call over the C++ one is
(this CPU figure - that benchmark's CPU median) / 2.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench/bench_python.py sites/mason_wall.yaml
"""
import statistics
import sys
import time

import boomgov


def main(site, rounds=5):
    artifact = boomgov.compile_site(site)
    run = boomgov.simulate(artifact, "paper")
    g = boomgov.Governor(artifact)
    samples = [(run["x"][i].copy(), run["applied"][i].copy(), run["requested"][i].copy()) for i in range(len(run["t"]))]
    reset, step, clock = g.reset, g.step, time.perf_counter_ns
    medians, cpu = [], []
    for _ in range(rounds):
        times = []
        c0 = time.process_time_ns()
        for x, v, r in samples:
            t0 = clock()
            reset(x, v)
            step(x, r)
            times.append(clock() - t0)
        cpu.append((time.process_time_ns() - c0) / len(samples) / 1000)
        medians.append(statistics.median(times) / 1000)
    print(f"python Governor.reset + step over {rounds} rounds of {len(samples)} pairs: CPU per pair "
          f"{statistics.median(cpu):.2f} us (rounds {', '.join(f'{m:.2f}' for m in cpu)}; includes the two "
          f"clock reads per pair), wall median {statistics.median(medians):.2f} us")


if __name__ == "__main__":
    main(sys.argv[1])
