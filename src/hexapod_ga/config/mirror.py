"""The Mantis's mirror image: a gait reflected through the body's vertical mid-plane (y -> -y).

The model is built symmetric about its x-z plane (``urdf/build_mantis_urdf.py``; docs/symmetry.md):
every leg mounts at the reflection (x, -y, z) of a leg's mount on the other side, with the same
links, masses, limits and motors. The joint frames are not reflections of each other (a
reflection makes a right-handed frame left-handed): each coxa frame is the body's turned by
-pi/2 (right) or +pi/2 (left) about z. A joint turning by q about the world axis a, reflected by
M = diag(1, -1, 1), turns by -q about M a (M R(a, q) M = R(M a, -q)); so the mirror leg's joint,
whose axis is a', turns by ``-(a' . M a) q``:

=====  ===========================  =======  ========  ==============================
joint  axis, right / left leg       M a      angle     genes
=====  ===========================  =======  ========  ==============================
coxa   +z / +z                      +z = a'  q -> -q   phi -> phi + pi, O -> -O
femur  -x / +x (the leg's -y axis)  -x = -a' q -> q    unchanged
tibia  -x / +x (as the femur)       -x = -a' q -> q    unchanged
=====  ===========================  =======  ========  ==============================

The mirror of a gait drives leg k's mirror with leg k's genes, the coxa's sinusoid negated:
``-(A sin(wt + phi) + O) = A sin(wt + phi + pi) - O``, the phase wrapped into [0, 2 pi) as the
operators wrap it. All else the controller does commutes with negating the coxa: its range is
symmetric (+-90 deg), so -O stays inside it and the clip commutes; the rate limit is symmetric;
a leg's standing and lifted poses are its mirror's with the coxa negated (the corner splay is
+0.6 rad on RA and LP, -0.6 on RP and LA), so a disabled leg's mirror is disabled alike. The GA's
initial distribution (A, phi and O uniform, O in a symmetric range) is its own mirror image.
"""

from __future__ import annotations

import numpy as np

from hexapod_ga.config import robot

# per joint (coxa, femur, tibia): the factor a joint's angle takes in the mirror image
MIRROR_SIGN = np.array([-1.0, 1.0, 1.0])


def mirror_legs(mantis: robot.Mantis) -> tuple[int, ...]:
    """Each leg's mirror image, from the mounts: the leg mounted at (x, -y, z) of its own.

    On six legs ``(3, 4, 5, 0, 1, 2)``: RP <-> LP, RM <-> LM, RA <-> LA.

    Raises:
        ValueError: a leg has no mirror image on the other side (a model that is not symmetric).
    """
    reflected = mantis.coxa_mounts * np.array([1.0, -1.0, 1.0])
    same = np.all(reflected[:, None, :] == mantis.coxa_mounts[None, :, :], axis=-1)  # (N, N)
    mirrors = []
    for leg in range(mantis.legs):
        (match,) = np.flatnonzero(same[leg]).tolist() or (None,)
        if match is None or mantis.is_right[match] == mantis.is_right[leg]:
            raise ValueError(f"{mantis.leg_label(leg)} has no mirror image on the other side")
        mirrors.append(match)
    return tuple(mirrors)


def mirror_leg(mantis: robot.Mantis, leg: int | None) -> int | None:
    """The mirror image of a leg index (None, no leg, stays None): the disabled leg's mirror."""
    leg = mantis.check_leg(leg, "leg", optional=True)
    return None if leg is None else mirror_legs(mantis)[leg]


def mirror_genome(genome: np.ndarray) -> np.ndarray:
    """The mirror image of gaits: leg k's genes drive its mirror, the coxa's sinusoid negated.

    Args:
        genome: ``(..., N, 3, 3)`` gaits of the N-legged Mantis (A, phi, O per joint).

    Returns:
        A new ``(..., N, 3, 3)`` array: leg ``mirror_legs[k]`` has leg k's genes, the coxa's
        phase moved by pi (wrapped into [0, 2 pi)) and its offset negated. Mirroring twice gives
        the gait back, the phases to within a rounding of 2 pi (4.4e-16 rad).
    """
    genome = np.asarray(genome, dtype=float)
    mantis = robot.mantis(genome.shape[-3]) if genome.ndim >= 3 else None
    if mantis is None or genome.shape[-3:] != mantis.genome_shape:
        raise ValueError(f"genome has shape {genome.shape}; expected (..., N legs, 3, 3)")
    # mirror_legs is an involution: the leg that gets leg k's genes is the one whose mirror is k
    mirrored = genome[..., list(mirror_legs(mantis)), :, :]
    negated = MIRROR_SIGN < 0
    mirrored[..., negated, robot.PHASE] = robot.wrap_phase(
        mirrored[..., negated, robot.PHASE] + np.pi
    )
    mirrored[..., negated, robot.OFFSET] = -mirrored[..., negated, robot.OFFSET]
    return mirrored
