"""The actuators' mechanical energy against the work of bang-bang motions, phase by phase, and the
energy models (bus, copper, electrical) and their motor data against closed forms."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.model import (
    ENERGY_MODELS,
    MotorData,
    RPR3Parameters,
    bus_energy_J,
    copper_loss_J,
    electrical_energy_J,
    load_robot,
    mechanical_energy_J,
    model_energy_J,
    motor_data_of,
    positive_work_J,
    require_motor_data,
    rpr3_mjcf,
)
from zonetraj.model.energy import MOTOR_TABLE, NEEDS_MOTORS

T = 2.0  # s; every motion switches its acceleration at T/2


def bang_bang(a: float, b: float, samples: int = 2001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """t (K,) in s and q̇, q̈ (K, 2) of two joints under constant accelerations that switch at
    T/2: joint 1 speeds up from rest at ``a`` and slows down to rest; joint 2 brakes at ``b``
    from b·T/2 to rest and speeds up backwards to −b·T/2."""
    t = np.linspace(0.0, T, samples)  # odd: a sample at the switch
    first = t <= T / 2
    qd = np.column_stack([np.where(first, a * t, a * (T - t)), b * (T / 2 - t)])
    qdd = np.column_stack([np.where(first, a, -a), np.full_like(t, -b)])
    return t, qd, qdd


def test_energy_is_the_work_of_every_phase_motoring_and_braking():
    """With inertias m = (2, 5) the actuators do ½ m v² in each phase: joint 1 gives its peak
    kinetic energy and takes it back, joint 2 takes it and gives it again. The net work is
    zero (same speeds at both ends), so only motoring and braking both counted, per joint, give
    Σ 2·½ m v_peak²."""
    t, qd, qdd = bang_bang(1.5, 0.8)
    m = np.array([2.0, 5.0])
    peak = np.array([1.5, 0.8]) * T / 2
    phases = 2 * 0.5 * m * peak ** 2  # per joint: the kinetic energy gained in one phase and lost in the other
    assert mechanical_energy_J(t, m * qdd, qd) == pytest.approx(phases.sum(), rel=1e-12)


def test_energy_of_a_bang_bang_slide_move_on_rpr3(rpr3):
    """rpr3's slide q2 alone, q3 = 0, with τ from the inverse dynamics: only the slide's actuator
    works (joint 3 holds the point mass still), and it moves the rod and the point mass,
    m2 + m3, up to the peak speed and back to rest."""
    t, qd_pair, qdd_pair = bang_bang(0.8, 0.0)
    qd, qdd = np.zeros((len(t), 3)), np.zeros((len(t), 3))
    qd[:, 1], qdd[:, 1] = qd_pair[:, 0], qdd_pair[:, 0]
    q = np.zeros((len(t), 3))
    q[:, 1] = -0.4 + np.concatenate([[0.0], np.cumsum((qd[1:, 1] + qd[:-1, 1]) / 2 * np.diff(t))])
    assert q[:, 1].max() <= rpr3.bounds[1, 1]  # the move stays in the slide's range
    tau = rpr3.dynamics.inverse(q, qd, qdd)
    p = RPR3Parameters()
    moved = p.m2 + p.m3
    assert np.allclose(tau[:, 1], moved * qdd[:, 1], rtol=1e-9)
    assert mechanical_energy_J(t, tau, qd) == pytest.approx(moved * (0.8 * T / 2) ** 2, rel=1e-9)


# The energy models (zonetraj.model.energy): closed forms of constant and sinusoidal motions.
MOTORS = MotorData(torque_constant=np.array([0.5, 0.25]), gear_ratio=np.array([4.0, 10.0]),
                   resistance=np.array([0.5, 2.0]), regeneration=0.3)


def constant(tau: list[float], qd: list[float], samples: int = 11) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.linspace(0.0, T, samples)
    return t, np.tile(tau, (samples, 1)), np.tile(qd, (samples, 1))


def test_every_model_of_constant_effort_and_speed_is_its_power_times_the_duration():
    """τ = (2, −3), q̇ = (0.5, 0.4): joint 1 motors at 1 W, joint 2 brakes at 1.2 W, net −0.2 W on
    the bus; the currents τ/(k_t G) are 1 A and −1.2 A."""
    t, tau, qd = constant([2.0, -3.0], [0.5, 0.4])
    powers = np.array([2.0 * 0.5, -3.0 * 0.4])
    currents = np.array([2.0 / (0.5 * 4.0), -3.0 / (0.25 * 10.0)])
    copper = float(MOTORS.resistance @ currents**2)
    net, eta = powers.sum(), MOTORS.regeneration
    electrical = copper + net
    expected = {"mechanical": np.abs(powers).sum(), "positive": powers.clip(0).sum(),
                "bus": -eta * -net, "copper": copper,
                "electrical": electrical if electrical > 0 else eta * electrical}
    for model in ENERGY_MODELS:
        assert model_energy_J(model, t, tau, qd, MOTORS) == pytest.approx(expected[model] * T, rel=1e-12), model
    assert copper_loss_J(t, tau, MOTORS) == pytest.approx(copper * T, rel=1e-12)


def test_the_bus_nets_one_joints_braking_against_anothers_motoring_and_recovers_eta_of_the_rest():
    """Joint 1 (m₁ = 2) speeds up from rest to v and back, q̇₁ = v sin(πt/T), while joint 2 (m₂ =
    5) slows from v to rest and speeds up backwards, q̇₂ = v cos(πt/T): each phase moves ½ m v².
    Motoring and braking alike cost (m₁ + m₂) v²; motoring only, m₁v²/2 + m₂v²/2; on a shared
    bus the first half nets (m₁ − m₂) v²/2 < 0 (recovered at η) and the second (m₂ − m₁) v²/2."""
    v, m = 1.3, np.array([2.0, 5.0])
    t = np.linspace(0.0, T, 4001)  # a sample at T/2, where both powers change sign
    phase = np.pi * t / T
    qd = v * np.column_stack([np.sin(phase), np.cos(phase)])
    qdd = v * np.pi / T * np.column_stack([np.cos(phase), -np.sin(phase)])
    tau = m * qdd
    half = (m[1] - m[0]) * v**2 / 2
    # the trapezoid rule's error on these sines, O((πh/T)²) relative at 4000 steps
    rtol = 1e-6
    assert mechanical_energy_J(t, tau, qd) == pytest.approx(m.sum() * v**2, rel=rtol)
    assert positive_work_J(t, tau, qd) == pytest.approx(m.sum() * v**2 / 2, rel=rtol)
    for eta in (0.0, 0.3, 1.0):
        assert bus_energy_J(t, tau, qd, eta) == pytest.approx(half - eta * half, rel=rtol, abs=rtol * half)


def test_a_braking_drive_returns_its_power_less_its_copper_heat_and_the_bus_keeps_eta_of_it():
    """One joint braking at τ = −2 N·m, q̇ = 1 rad/s with k_t G = 2 N·m/A (a 1 A current) and
    R = 0.5 Ω: it returns 2 W, its winding burns 0.5 W, the bus recovers η·1.5 W; with a larger
    R the copper heat exceeds the braking power and the bus supplies the difference."""
    t, tau, qd = constant([-2.0], [1.0])
    for resistance, eta in ((0.5, 0.0), (0.5, 0.6), (3.0, 0.6)):
        motors = MotorData(np.array([0.5]), np.array([4.0]), np.array([resistance]), regeneration=eta)
        net = resistance * 1.0**2 - 2.0
        expected = net if net > 0 else eta * net
        assert electrical_energy_J(t, tau, qd, motors) == pytest.approx(expected * T, rel=1e-12)
        assert copper_loss_J(t, tau, motors) == pytest.approx(resistance * T, rel=1e-12)


@pytest.mark.parametrize("values", [{"torque_constant": [0.0, 1.0]}, {"resistance": [-1.0, 1.0]},
                                    {"gear_ratio": [1.0]}, {"regeneration": 1.5}])
def test_bad_motor_data_is_refused(values):
    fields = {"torque_constant": [1.0, 1.0], "gear_ratio": [1.0, 1.0], "resistance": [1.0, 1.0]} | values
    with pytest.raises(InputError, match="motor data"):
        MotorData(**fields)


def test_the_models_that_need_motor_data_say_so():
    t, tau, qd = constant([1.0], [1.0])
    for model in NEEDS_MOTORS:
        with pytest.raises(InputError, match="motor data"):
            model_energy_J(model, t, tau, qd)
    with pytest.raises(InputError, match="not one of"):
        model_energy_J("thermal", t, tau, qd)


REAL = ("ur5", "panda", "xarm7", "kinova")


@pytest.mark.parametrize("arm", ("rpr3", *REAL))
def test_the_package_table_has_every_joint_of_the_arm_with_its_source(arm):
    """Every value of models/motors.toml is sourced or says it is assumed, and the assumed ones
    follow the stated rule: the copper loss at the joint's effort limit is 100 W."""
    robot = load_robot(arm)
    motors = motor_data_of(robot)
    assert motors is not None and motors.torque_constant.shape == (robot.n,)
    table = tomllib.loads((Path(__file__).parents[2] / "models" / MOTOR_TABLE).read_text())[robot.name]
    for name, limit, weight in zip(robot.joint_names, robot.effort_limits, motors.copper_weights):
        source = table[name]["source"]
        assert source
        if source.startswith("assumed"):
            assert weight * limit**2 == pytest.approx(100.0, rel=1e-5), name


def test_a_table_beside_the_model_takes_precedence_and_must_cover_every_joint(tmp_path):
    model = tmp_path / "arm.xml"
    model.write_text(rpr3_mjcf())
    robot = load_robot(model)
    beside = tmp_path / "arm.motors.toml"
    joints = "".join(f"[{robot.name}.{name}]\ntorque_constant = {k}\ngear_ratio = 2\nresistance = 3\n"
                     for name, k in zip(robot.joint_names, (0.1, 0.2, 0.3)))
    beside.write_text(f"[{robot.name}]\nregeneration = 0.25\n" + joints)
    motors = motor_data_of(robot)
    assert np.array_equal(motors.torque_constant, [0.1, 0.2, 0.3]) and motors.regeneration == 0.25
    assert motors.source == f"arm.motors.toml [{robot.name}]"
    beside.write_text(joints.split(f"[{robot.name}.{robot.joint_names[2]}]")[0])
    with pytest.raises(InputError, match=f"no joint {robot.joint_names[2]}"):
        motor_data_of(robot)


def test_an_arm_without_motor_data_is_refused_only_by_the_models_that_need_them(tmp_path):
    model = tmp_path / "other.xml"
    model.write_text(rpr3_mjcf().replace('model="rpr3"', 'model="other"'))
    robot = load_robot(model)
    assert robot.name == "other" and motor_data_of(robot) is None
    assert require_motor_data(robot, "bus") is None
    with pytest.raises(InputError, match=r"other\.motors\.toml"):
        require_motor_data(robot, "copper")
