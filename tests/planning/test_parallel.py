"""Planning in parallel workers, as a Dask study will: threads sharing a process, and worker
processes that receive the robot and the zone pickled."""

from __future__ import annotations

import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np

from zonetraj.planning import PlanOptions, TranscriptionOptions, plan

PAIRS = [(np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])),
         (np.array([0.0, -0.2, -1.0]), np.array([3.0, -0.2, 1.0]))]


def planned(robot, zone, pair) -> tuple[np.ndarray, int]:
    result = plan(robot, *pair, zone=zone, mode="inside", objective="energy", duration_s=2.0,
                  options=PlanOptions(transcription=TranscriptionOptions(intervals=30)))
    return result.dense.q, result.iterations


def test_concurrent_plans_in_threads_equal_serial_ones(rpr3, rpr3_zone):
    # A solver shared between threads corrupted CasADi's work memory (and mixed up IPOPT's stats).
    pairs = PAIRS * 2
    serial = [planned(rpr3, rpr3_zone, pair) for pair in pairs]
    with ThreadPoolExecutor(max_workers=len(pairs)) as pool:
        threaded = list(pool.map(lambda pair: planned(rpr3, rpr3_zone, pair), pairs))
    for (q_serial, iterations_serial), (q_threaded, iterations_threaded) in zip(serial, threaded):
        assert np.array_equal(q_serial, q_threaded)
        assert iterations_serial == iterations_threaded


def test_robot_and_zone_survive_pickling_after_use(rpr3, rpr3_zone):
    # Their caches (CasADi graphs, compiled-library handles) stay behind and are rebuilt.
    q = np.random.default_rng(3).uniform(-1.0, 1.0, (20, 3))
    tau, g = rpr3.dynamics.inverse(q, q, q), rpr3_zone.g(q)
    robot_copy, zone_copy = pickle.loads(pickle.dumps(rpr3)), pickle.loads(pickle.dumps(rpr3_zone))
    assert np.array_equal(robot_copy.dynamics.inverse(q, q, q), tau)
    assert np.array_equal(zone_copy.g(q), g)
    assert zone_copy.digest == rpr3_zone.digest and zone_copy.part(q[0]) == rpr3_zone.part(q[0])


def test_plans_in_spawned_worker_processes_equal_serial_ones(rpr3, rpr3_zone):
    serial = [planned(rpr3, rpr3_zone, pair) for pair in PAIRS]
    context = multiprocessing.get_context("spawn")  # as Dask's worker processes start
    with ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
        remote = list(pool.map(planned, [rpr3] * len(PAIRS), [rpr3_zone] * len(PAIRS), PAIRS))
    for (q_serial, iterations_serial), (q_remote, iterations_remote) in zip(serial, remote):
        assert np.array_equal(q_serial, q_remote)
        assert iterations_serial == iterations_remote
