"""Head pose and gaze from camera coordinates to the head's (CONVENTIONS.md), relative to a baseline.

OpenFace's frame is the camera's (OpenCV): X to the image's right, Y down, Z away from the camera. Its
``pose_R*`` are the Euler angles (radians) of R = Rx(pose_Rx) Ry(pose_Ry) Rz(pose_Rz), which turns the
head model (facing the camera at R = I) into the camera frame. A subject facing the camera has their
left on the image's right, their up along -Y and their face's forward (out of the face) along -Z, so
the head's axes (x to the face's left, y up, z forward) are the camera's under C = diag(1, -1, -1).

Head: the rotation from the baseline head to the current one in the baseline head's own axes,
C (R_base^T R) C, decomposed in the rig's order R = Ry(yaw) Rx(-pitch) Rz(-roll) (``Rig.deform``):
yaw + turns toward the subject's left (AU51), pitch + up (AU53), roll + the crown to the subject's left (AU55).

Gaze: OpenFace's ``gaze_angle_x/y`` are atan2(g_x, -g_z) and atan2(g_y, -g_z) of the gaze direction g
in camera coordinates (both 0 looking into the camera). The direction is taken into the head's frame
(C R^T g), where yaw = atan2(x, z) (+ toward the subject's left, AU61) and pitch = atan2(y, hypot(x, z))
(+ up, AU63), then the baseline's eye angles are subtracted: eyes rotate in the head, so a head turn with
the eyes fixed on the camera turns the eyes the other way in the head.
"""

from __future__ import annotations

import numpy as np

_C = np.diag([1.0, -1.0, -1.0])


def euler_xyz(rx: np.ndarray, ry: np.ndarray, rz: np.ndarray) -> np.ndarray:
    """(T, 3, 3) rotation matrices Rx(rx) Ry(ry) Rz(rz) (OpenFace's Euler2RotationMatrix), angles in radians."""
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    R = np.empty((len(rx), 3, 3))
    R[:, 0, 0] = cy * cz
    R[:, 0, 1] = -cy * sz
    R[:, 0, 2] = sy
    R[:, 1, 0] = cx * sz + sx * sy * cz
    R[:, 1, 1] = cx * cz - sx * sy * sz
    R[:, 1, 2] = -sx * cy
    R[:, 2, 0] = sx * sz - cx * sy * cz
    R[:, 2, 1] = sx * cz + cx * sy * sz
    R[:, 2, 2] = cx * cy
    return R


def rig_angles(R: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(yaw, pitch, roll) degrees, each (T,), of (T, 3, 3) head-frame rotations R = Ry(yaw) Rx(-pitch) Rz(-roll)."""
    yaw = np.arctan2(R[:, 0, 2], R[:, 2, 2])
    b = np.arcsin(np.clip(-R[:, 1, 2], -1.0, 1.0))
    c = np.arctan2(R[:, 1, 0], R[:, 1, 1])
    return np.degrees(yaw), -np.degrees(b), -np.degrees(c)


def baseline_rows(valid: np.ndarray, spec: str) -> np.ndarray | None:
    """Indices of the rows that define the neutral pose ('median' uses all valid rows), None for 'none'."""
    kind, _, n = spec.partition(":")
    if kind == "none":
        return None
    good = np.flatnonzero(valid)
    if len(good) == 0:
        return good
    if kind == "first":
        return good[: int(n)]
    if kind == "frame":
        k = int(n)
        # The given frame, or the nearest valid one if tracking failed there.
        return good[[int(np.argmin(np.abs(good - k)))]]
    return good


def _mean_rotation(R: np.ndarray) -> np.ndarray:
    """The rotation nearest to the mean of (N, 3, 3) rotations (SVD projection); I for none."""
    if len(R) == 0:
        return np.eye(3)
    U, _, Vt = np.linalg.svd(R.mean(axis=0))
    M = U @ Vt
    if np.linalg.det(M) < 0:
        U[:, -1] *= -1
        M = U @ Vt
    return M


def _median_rotation(R: np.ndarray) -> np.ndarray:
    """A robust centre: the mean rotation of the rows whose angle to the first mean is at most the median."""
    M = _mean_rotation(R)
    if len(R) < 3:
        return M
    cos = (np.einsum("ij,nij->n", M, R) - 1.0) / 2.0  # trace(M^T R) = 1 + 2 cos(angle)
    keep = cos >= np.median(cos)
    return _mean_rotation(R[keep])


def head_channels(rx, ry, rz, rows: np.ndarray | None) -> dict[str, np.ndarray]:
    """OpenFace ``pose_R*`` (radians, (T,)) -> head_yaw/pitch/roll (T,) degrees relative to the baseline rows."""
    R = euler_xyz(np.asarray(rx, float), np.asarray(ry, float), np.asarray(rz, float))
    base = np.eye(3) if rows is None else _median_rotation(R[rows])
    rel = _C @ (base.T @ R) @ _C
    yaw, pitch, roll = rig_angles(rel)
    return {"head_yaw": yaw, "head_pitch": pitch, "head_roll": roll}


def gaze_channels(ax, ay, rx=None, ry=None, rz=None, rows: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """OpenFace ``gaze_angle_x/y`` (radians) -> eyes_yaw/pitch (T,) degrees in the head, relative to the baseline.

    Without head pose the head is taken to face the camera.
    """
    ax, ay = np.asarray(ax, float), np.asarray(ay, float)
    g = np.stack([np.tan(ax), np.tan(ay), -np.ones_like(ax)], axis=1)
    g /= np.linalg.norm(g, axis=1, keepdims=True)
    if rx is not None:
        R = euler_xyz(np.asarray(rx, float), np.asarray(ry, float), np.asarray(rz, float))
        g = np.einsum("nji,nj->ni", R, g)  # R^T g: into the head model's axes
    h = g @ _C.T
    yaw = np.degrees(np.arctan2(h[:, 0], h[:, 2]))
    pitch = np.degrees(np.arctan2(h[:, 1], np.hypot(h[:, 0], h[:, 2])))
    if rows is not None and len(rows):
        yaw = yaw - np.median(yaw[rows])
        pitch = pitch - np.median(pitch[rows])
    return {"eyes_yaw": yaw, "eyes_pitch": pitch}
