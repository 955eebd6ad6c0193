"""The central pattern generator: joint commands of a gait, step by step.

For each of the N x 3 joints (18 on six legs), ``theta(t) = A * sin(2*pi*f*t + phi) + O`` with one
shared frequency f (the paper's equation 1). Each control step's command is clipped to the joint's
range (the paper's ranges, ``robot.JOINT_LOWER``/``JOINT_UPPER``) and then to within
``max_step_change_deg`` (5 deg) of the command of the step before. A disabled leg ignores its genes:
it holds the standing pose (``locked``, its joints braked: ``robot.LOCKED_TORQUE_FACTOR`` times the
motor torque), the lifted pose (``lifted``), or gets no motor torque at all (``limp``). Besides the
leg disabled during evolution (``ablate``), more legs can be failed, each in its own mode
(``failed``): the post-evolution robustness tests (``hexapod_ga.replay.robustness_tests``) fail a
leg of an evolved gait.

The commands are pure feed-forward (they do not depend on the measured angles), so the whole
sequence is computed before the simulation starts, vectorised over joints.

Timing: the robot starts every evaluation at rest in the standing pose (the simulator's saved
state). During ``settle_steps`` control steps the commands move, rate-limited, from the standing
pose towards the gait's pose at t = 0; then the window's control step k commands theta(k * dt).
"""

from __future__ import annotations

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import AblateMode, ControllerConfig
from hexapod_ga.sim.simulator import MotorPlan


def oscillator_angles(genome: np.ndarray, times: np.ndarray, frequency: float) -> np.ndarray:
    """Unclipped joint angles ``A sin(2 pi f t + phi) + O``.

    Args:
        genome: (N, 3, 3) amplitudes, phases, offsets (rad).
        times: (T,) seconds.
        frequency: Hz.

    Returns:
        (T, N, 3) angles (rad).
    """
    amplitude = genome[..., robot.AMPLITUDE]
    phase = genome[..., robot.PHASE]
    offset = genome[..., robot.OFFSET]
    arg = 2.0 * np.pi * frequency * times[:, None, None] + phase
    return amplitude * np.sin(arg) + offset


def rate_limit(desired: np.ndarray, start: np.ndarray, max_change: float) -> np.ndarray:
    """Clip each step's command to within ``max_change`` of the command before.

    Args:
        desired: (T, J) wished-for commands (rad).
        start: (J,) the command in force before the first step (rad).
        max_change: largest change per step (rad).

    Returns:
        (T, J) commands.
    """
    out = np.empty_like(desired)
    previous = start
    for k in range(desired.shape[0]):  # sequential by nature; 625 tiny steps cost ~1 ms
        previous = np.clip(desired[k], previous - max_change, previous + max_change)
        out[k] = previous
    return out


def check_failed_legs(
    failed: tuple[tuple[int, AblateMode | str], ...],
    ablate: int | None = None,
    mantis: robot.Mantis | None = None,
) -> tuple[tuple[int, AblateMode], ...]:
    """Check legs failed on top of the disabled one; return them with their modes as enums.

    Args:
        failed: ``(leg, mode)`` pairs, leg 0 to N-1, each leg at most once.
        ablate: the leg disabled during evolution (None: none), which cannot fail again.
        mantis: the robot (the six-legged Mantis by default).

    Raises:
        ValueError: naming the pair that is not allowed and what is.
    """
    mantis = robot.mantis() if mantis is None else mantis
    checked: list[tuple[int, AblateMode]] = []
    seen = set() if ablate is None else {ablate}
    for pair in failed:
        try:
            leg, mode = pair
        except (TypeError, ValueError):
            raise ValueError(f"failed={pair!r} is not a (leg, mode) pair") from None
        leg = mantis.check_leg(leg, "failed leg")
        if leg in seen:
            raise ValueError(
                f"failed leg={leg} is not allowed: a leg index 0-{mantis.legs - 1}, once, other "
                f"than the disabled leg (ablate={ablate})"
            )
        try:
            mode = AblateMode(mode)
        except ValueError:
            allowed = ", ".join(m.value for m in AblateMode)
            raise ValueError(f"failed mode={mode!r} is not known; allowed: {allowed}") from None
        seen.add(int(leg))
        checked.append((int(leg), mode))
    return tuple(checked)


def _disable(
    mantis: robot.Mantis, desired: np.ndarray, max_torque: np.ndarray, leg: int, mode: AblateMode
) -> None:
    """Make one leg ignore its genes, in place: (T, N, 3) commands and (N, 3) torque limits."""
    pose = mantis.lifted_pose if mode is AblateMode.lifted else mantis.standing_pose
    desired[:, leg, :] = pose[leg]
    if mode is AblateMode.limp:
        max_torque[leg, :] = 0.0
    elif mode is AblateMode.locked:
        max_torque[leg, :] *= robot.LOCKED_TORQUE_FACTOR


def motor_plan(
    genome: np.ndarray,
    *,
    controller: ControllerConfig,
    control_step: float,
    settle_steps: int,
    window_steps: int,
    ablate: int | None = None,
    ablate_mode: AblateMode = AblateMode.locked,
    failed: tuple[tuple[int, AblateMode], ...] = (),
) -> MotorPlan:
    """The commands of one evaluation.

    Args:
        genome: (N, 3, 3) gait parameters (validated by the caller); N legs make the robot
            ``robot.mantis(N)``.
        controller: frequency and rate limit.
        control_step: seconds per control step (0.032).
        settle_steps: control steps before the window.
        window_steps: control steps in the evaluation window (625 for 20 s).
        ablate: the disabled leg (0 to N-1) or None.
        ablate_mode: what the disabled leg does.
        failed: more disabled legs, ``(leg, mode)`` each, on top of ``ablate`` (checked by
            :func:`check_failed_legs`).

    Returns:
        The motor plan; its targets stay inside the joint ranges and change by at most the rate
        limit per step, starting from the standing pose.
    """
    times = np.arange(window_steps) * control_step
    mantis = robot.mantis(len(genome))
    desired = oscillator_angles(genome, times, controller.frequency)  # (T, N, 3)
    desired = np.concatenate([np.repeat(desired[:1], settle_steps, axis=0), desired], axis=0)
    max_torque = np.tile(robot.JOINT_MAX_TORQUE, (mantis.legs, 1))
    if ablate is not None:
        _disable(mantis, desired, max_torque, ablate, ablate_mode)
    for leg, mode in check_failed_legs(failed, ablate, mantis):
        _disable(mantis, desired, max_torque, leg, mode)
    desired = np.clip(desired, robot.JOINT_LOWER, robot.JOINT_UPPER)
    targets = rate_limit(
        desired.reshape(desired.shape[0], mantis.n_joints),
        mantis.standing_pose.reshape(-1),
        np.deg2rad(controller.max_step_change_deg),
    )
    return MotorPlan(targets=targets, max_torque=max_torque.reshape(-1), settle_steps=settle_steps)
