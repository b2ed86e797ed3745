"""Every frame and unit conversion of the product, in one place (docs/CONTRACTS.md).

World frames: NED (x north, y east, z down; PX4/MAVLink) and ENU (x east, y north, z up; maps).
Body frames: FRD (PX4) and FLU (ROS). Quaternions are `q_wxyz`, body -> world.

>>> import numpy as np
>>> enu_to_ned(np.array([1.0, 2.0, 3.0]))
array([ 2.,  1., -3.])
>>> ned_to_enu(enu_to_ned(np.array([1.0, 2.0, 3.0])))
array([1., 2., 3.])
"""
from __future__ import annotations

import math

import numpy as np

# The permutation taking ENU coordinates to NED coordinates (its own inverse).
_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
# FRD <-> FLU: flip y and z (its own inverse).
_FRD_FLU = np.diag([1.0, -1.0, -1.0])

WORLD_FRAMES = ("ENU", "NED")


def enu_to_ned(v_enu: np.ndarray) -> np.ndarray:
    """Vector(s) (..., 3) from ENU to NED."""
    return np.asarray(v_enu, dtype=float) @ _ENU_NED.T


def ned_to_enu(v_ned: np.ndarray) -> np.ndarray:
    """Vector(s) (..., 3) from NED to ENU."""
    return np.asarray(v_ned, dtype=float) @ _ENU_NED.T


def map_to_ned(v_map: np.ndarray, frame: str) -> np.ndarray:
    """Vector(s) from a map's declared frame ('ENU' or 'NED') to NED."""
    if frame == "NED":
        return np.array(v_map, dtype=float)
    if frame == "ENU":
        return enu_to_ned(v_map)
    raise ValueError(f"unknown world frame {frame!r}; expected one of {WORLD_FRAMES}")


def ned_to_map(v_ned: np.ndarray, frame: str) -> np.ndarray:
    """Vector(s) from NED to a map's declared frame ('ENU' or 'NED')."""
    if frame == "NED":
        return np.array(v_ned, dtype=float)
    if frame == "ENU":
        return ned_to_enu(v_ned)
    raise ValueError(f"unknown world frame {frame!r}; expected one of {WORLD_FRAMES}")


def frd_to_flu(v_frd: np.ndarray) -> np.ndarray:
    """Body vector(s) from FRD to FLU (also the inverse)."""
    return np.asarray(v_frd, dtype=float) @ _FRD_FLU


def flu_to_frd(v_flu: np.ndarray) -> np.ndarray:
    """Body vector(s) from FLU to FRD."""
    return np.asarray(v_flu, dtype=float) @ _FRD_FLU


def quat_to_rot(q_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion (w, x, y, z): v_world = R @ v_body.

    The quaternion is normalized first; a zero or non-finite quaternion raises ValueError.
    """
    q = np.asarray(q_wxyz, dtype=float)
    if q.shape != (4,):
        raise ValueError(f"quaternion {q.tolist()} is not a rotation")
    w, x, y, z = q.tolist()        # on Python floats: this runs per tick on both sides
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if not math.isfinite(n) or n < 1e-9:
        raise ValueError(f"quaternion {q.tolist()} is not a rotation")
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def tilt_deg(q_wxyz) -> float:
    """Tilt of a body FRD -> NED attitude: the angle between body z and NED down (0 level, 180
    inverted), degrees: cos = R[2, 2] = (w^2 - x^2 - y^2 + z^2) / |q|^2.

    >>> round(tilt_deg((math.cos(0.25), math.sin(0.25), 0.0, 0.0)), 6)   # rolled 0.5 rad
    28.64789
    """
    w, x, y, z = (float(c) for c in q_wxyz)
    n2 = w * w + x * x + y * y + z * z
    if not (n2 > 1e-18 and math.isfinite(n2)):
        return math.nan
    c = (w * w - x * x - y * y + z * z) / n2
    return math.degrees(math.acos(1.0 if c > 1.0 else -1.0 if c < -1.0 else c))


def rot_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w >= 0 of a rotation matrix (Shepperd's method; on
    Python floats: this runs per telemetry message)."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = np.asarray(R, dtype=float).tolist()
    tr = r00 + r11 + r22
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = (0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s)
    elif r00 > r11 and r00 > r22:
        s = 2.0 * math.sqrt(1.0 + r00 - r11 - r22)
        q = ((r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s)
    elif r11 > r22:
        s = 2.0 * math.sqrt(1.0 + r11 - r00 - r22)
        q = ((r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r22 - r00 - r11)
        q = ((r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s)
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if q[0] < 0:
        n = -n
    return np.array([q[0] / n, q[1] / n, q[2] / n, q[3] / n])


def quat_mul(a_wxyz: np.ndarray, b_wxyz: np.ndarray) -> np.ndarray:
    """Hamilton product a * b (apply b first, then a)."""
    aw, ax, ay, az = a_wxyz
    bw, bx, by, bz = b_wxyz
    return np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


# Rotation of FLU body axes into FRD, and of ENU world axes into NED, as quaternions.
Q_FRD_FLU = np.array([0.0, 1.0, 0.0, 0.0])           # 180 deg about x
Q_NED_ENU = np.array([0.0, np.sqrt(0.5), np.sqrt(0.5), 0.0])  # x<->y swap, z flip


def quat_ned_frd_to_enu_flu(q_ned_frd: np.ndarray) -> np.ndarray:
    """Attitude FRD->NED (PX4) as FLU->ENU (ROS): q_enu_flu = q_enu_ned * q_ned_frd * q_frd_flu."""
    q_enu_ned = Q_NED_ENU * np.array([1, -1, -1, -1])  # inverse of a unit quaternion
    q = quat_mul(quat_mul(q_enu_ned, np.asarray(q_ned_frd, float)), Q_FRD_FLU)
    return q if q[0] >= 0 else -q


def quat_enu_flu_to_ned_frd(q_enu_flu: np.ndarray) -> np.ndarray:
    """Inverse of quat_ned_frd_to_enu_flu."""
    q_frd_flu_inv = Q_FRD_FLU * np.array([1, -1, -1, -1])
    q = quat_mul(quat_mul(Q_NED_ENU, np.asarray(q_enu_flu, float)), q_frd_flu_inv)
    return q if q[0] >= 0 else -q


def euler_frd_from_rot(R_ned_frd: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) in rad, ZYX convention, as in MAVLink ATTITUDE."""
    (r00, _, _), (r10, _, _), (r20, r21, r22) = np.asarray(R_ned_frd, dtype=float).tolist()
    roll = math.atan2(r21, r22)        # on Python floats (per telemetry message); NaN stays NaN
    pitch = -math.asin(1.0 if r20 > 1.0 else -1.0 if r20 < -1.0 else r20)
    yaw = math.atan2(r10, r00)
    return np.array([roll, pitch, yaw])


def rot_from_euler(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R_ned_frd from ZYX Euler angles (rad)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([
        [cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy],
        [cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy],
        [-sp, sr * cp, cr * cp],
    ])


# -- MAVLink ODOMETRY (331) <-> NED state --------------------------------------------------------
# MAV_FRAME ids: world frames ODOMETRY may use for its pose, and the body frame of its twist.
MAV_FRAME_LOCAL_NED, MAV_FRAME_BODY_FRD, MAV_FRAME_LOCAL_FRD = 1, 12, 20
ODOMETRY_WORLD_FRAMES = (MAV_FRAME_LOCAL_NED, MAV_FRAME_LOCAL_FRD)
ODOMETRY_TWIST_FRAMES = (MAV_FRAME_BODY_FRD, MAV_FRAME_LOCAL_NED, MAV_FRAME_LOCAL_FRD)


class FrameError(ValueError):
    """An ODOMETRY frame the companion does not convert."""


def odometry_to_ned(frame_id: int, child_frame_id: int, p, q_wxyz, v_child, omega_frd):
    """(p_ned, v_ned, q_wxyz, omega_frd) of an ODOMETRY message (docs/CONTRACTS.md, "ODOMETRY"):
    pose in frame_id LOCAL_NED (or LOCAL_FRD: PX4's local frame without a heading reference, used
    as is), q body FRD -> that frame, velocity in child_frame_id: the world frame itself (PX4
    v1.16: child LOCAL_NED) or BODY_FRD (MAVLink's other use; rotated here), body rates FRD.
    FrameError on other frames."""
    if frame_id not in ODOMETRY_WORLD_FRAMES:
        raise FrameError(f"ODOMETRY frame_id {frame_id} (expected LOCAL_NED 1 or LOCAL_FRD 20)")
    if child_frame_id not in ODOMETRY_TWIST_FRAMES:
        raise FrameError(f"ODOMETRY child_frame_id {child_frame_id} (expected BODY_FRD 12, LOCAL_NED 1 or LOCAL_FRD 20)")
    q = np.asarray(q_wxyz, dtype=float)
    v = np.asarray(v_child, dtype=float)
    v_ned = quat_to_rot(q) @ v if child_frame_id == MAV_FRAME_BODY_FRD else v.copy()
    return np.asarray(p, dtype=float), v_ned, q, np.asarray(omega_frd, dtype=float)


def ned_to_odometry(p_ned, v_ned, q_wxyz, omega_frd, child_frame_id: int = MAV_FRAME_LOCAL_NED):
    """The inverse: (frame_id LOCAL_NED, child_frame_id, p, q, v in the child frame, omega_frd).
    The default child frame is PX4 v1.16's (LOCAL_NED: the velocity stays NED)."""
    if child_frame_id not in (MAV_FRAME_LOCAL_NED, MAV_FRAME_BODY_FRD):
        raise FrameError(f"child_frame_id {child_frame_id} (LOCAL_NED 1 or BODY_FRD 12)")
    q = np.asarray(q_wxyz, dtype=float)
    v = np.asarray(v_ned, dtype=float)
    v_child = quat_to_rot(q).T @ v if child_frame_id == MAV_FRAME_BODY_FRD else v.copy()
    return (MAV_FRAME_LOCAL_NED, int(child_frame_id), np.asarray(p_ned, dtype=float), q, v_child,
            np.asarray(omega_frd, dtype=float))


# -- geodetic <-> local NED (PX4's MapProjection: azimuthal equidistant about a reference) ----------
EARTH_RADIUS_M = 6371000.0      # PX4's CONSTANTS_RADIUS_OF_EARTH


def geodetic_to_ned(lat_deg: float, lon_deg: float, alt_m: float,
                    ref_lat_deg: float, ref_lon_deg: float, ref_alt_m: float) -> np.ndarray:
    """Local NED (m) of a WGS-84 point, about the reference (e.g. EKF2's origin), as PX4 projects.

    Altitudes are AMSL metres (up); z = ref_alt - alt.
    >>> np.round(geodetic_to_ned(47.3978, 8.5456, 490.0, 47.3977, 8.5456, 488.0), 3)
    array([11.119,  0.   , -2.   ])
    """
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    lat0, lon0 = np.radians(ref_lat_deg), np.radians(ref_lon_deg)
    cos_dlon = np.cos(lon - lon0)
    arg = np.clip(np.sin(lat0) * np.sin(lat) + np.cos(lat0) * np.cos(lat) * cos_dlon, -1.0, 1.0)
    c = np.arccos(arg)
    k = np.where(np.abs(c) > 1e-12, c / np.where(np.abs(c) > 1e-12, np.sin(c), 1.0), 1.0)
    x = k * (np.cos(lat0) * np.sin(lat) - np.sin(lat0) * np.cos(lat) * cos_dlon) * EARTH_RADIUS_M
    y = k * np.cos(lat) * np.sin(lon - lon0) * EARTH_RADIUS_M
    return np.array([x, y, np.asarray(ref_alt_m, float) - np.asarray(alt_m, float)], dtype=float)


def ned_to_geodetic(p_ned, ref_lat_deg: float, ref_lon_deg: float, ref_alt_m: float):
    """(lat_deg, lon_deg, alt_m AMSL) of a local NED point: the inverse of geodetic_to_ned."""
    x, y = float(p_ned[0]) / EARTH_RADIUS_M, float(p_ned[1]) / EARTH_RADIUS_M
    lat0, lon0 = np.radians(ref_lat_deg), np.radians(ref_lon_deg)
    c = float(np.hypot(x, y))
    if c < 1e-15:
        lat, lon = lat0, lon0
    else:
        sin_c, cos_c = np.sin(c), np.cos(c)
        lat = np.arcsin(cos_c * np.sin(lat0) + x * sin_c * np.cos(lat0) / c)
        lon = lon0 + np.arctan2(y * sin_c, c * np.cos(lat0) * cos_c - x * np.sin(lat0) * sin_c)
    return float(np.degrees(lat)), float(np.degrees(lon)), float(ref_alt_m - float(p_ned[2]))
