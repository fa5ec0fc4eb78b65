"""Do two Python threads run two swelldem simulations at once? (the module releases the GIL)

Times the same two simulations (one engine thread each, two seeds of one scene) run one after the
other and run on two Python threads at once, interleaved over a few repetitions, and prints each
repetition's wall times and their ratio threads / in-a-row. On two idle cores the ratio is near
0.5 when the GIL is released during a run and near 1.0 when it is not; on a loaded machine it says
little. Both ways give the same curves (checked). About a minute on a quiet 2-core machine.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_threads.py [repetitions] [n_particles] [steps]
"""
import statistics
import sys
import threading
import time

import numpy as np

import swelldem


def scenes(n_particles, steps):
    base = {"n_particles": n_particles, "steps": steps, "curve_points": 10, "driver": "rate"}
    return [dict(base, seed=1), dict(base, seed=2)]


def in_a_row(pair):
    return [swelldem.simulate(set=s, threads=1)["curve"]["dh_h0"] for s in pair]


def on_two_threads(pair):
    curves = [None, None]

    def run(i):
        curves[i] = swelldem.simulate(set=pair[i], threads=1)["curve"]["dh_h0"]

    workers = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    return curves


def timed(job, pair):
    start = time.perf_counter()
    curves = job(pair)
    return time.perf_counter() - start, curves


def main():
    repetitions = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    n_particles = int(sys.argv[2]) if len(sys.argv) > 2 else 100
    steps = int(sys.argv[3]) if len(sys.argv) > 3 else 1500000
    pair = scenes(n_particles, steps)
    print(f"two simulations of {n_particles} particles, {steps} swelling steps each, one engine thread each")
    print("repetition  in_a_row_s  two_threads_s  ratio")
    ratios = []
    for k in range(repetitions):
        serial_s, serial = timed(in_a_row, pair)
        threaded_s, threaded = timed(on_two_threads, pair)
        if not all(np.array_equal(a, b) for a, b in zip(serial, threaded)):
            raise SystemExit("python_threads: the threaded curves differ from the serial ones")
        ratios.append(threaded_s / serial_s)
        print(f"{k + 1:10d}  {serial_s:10.2f}  {threaded_s:13.2f}  {ratios[-1]:5.2f}")
    print(f"median ratio two_threads / in_a_row: {statistics.median(ratios):.2f} "
          "(0.5: the two ran at once; 1.0: one after the other)")


if __name__ == "__main__":
    main()
