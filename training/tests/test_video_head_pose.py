import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from speechface_training.video.head_pose import (
    JAW_ADJACENT_RIGID_IDS,
    canonical_face_cm,
    fit_similarity,
    remove_head_pose,
    rigid_landmark_basis,
    rotation_to_pitch_yaw_roll,
)

NOSE_TIP = 4


def _pose(canonical: np.ndarray, rotation: np.ndarray, scale: float, shift: np.ndarray) -> np.ndarray:
    return (scale * canonical @ rotation.T + shift)[None]  # (1, 478, 3)


def test_rigid_basis_has_mediapipes_33_ids_and_drops_the_jaw_adjacent_ones_by_default():
    all_ids, all_weights = rigid_landmark_basis(drop_jaw_adjacent=False)
    ids, weights = rigid_landmark_basis()
    assert all_ids.size == 33 and ids.size == 31
    assert not np.isin(JAW_ADJACENT_RIGID_IDS, ids).any()
    assert all_weights.sum() == pytest.approx(1.0) and weights.sum() == pytest.approx(1.0)
    assert all_weights[all_ids == 129][0] == pytest.approx(all_weights.max())


def test_canonical_face_has_478_vertices_with_the_face_left_on_plus_x():
    face = canonical_face_cm()
    assert face.shape == (478, 3)
    assert face[473, 0] > 0 > face[468, 0]  # left pupil on +x, right on −x
    assert face[NOSE_TIP, 2] > face[473, 2]  # the nose is in front of the eyes (+z forward)


def test_fit_similarity_recovers_a_known_scale_rotation_and_translation():
    rng = np.random.default_rng(1)
    source = rng.normal(size=(40, 3))
    weights = rng.uniform(0.1, 1.0, size=40)
    weights /= weights.sum()
    rotation = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    target = 2.5 * source @ rotation.T + np.array([1.0, -2.0, 3.0])
    scale, fitted, shift = fit_similarity(source[None], target, weights)
    assert scale[0] == pytest.approx(2.5, rel=1e-9)
    np.testing.assert_allclose(fitted[0], rotation, atol=1e-9)
    np.testing.assert_allclose(shift[0], [1.0, -2.0, 3.0], atol=1e-9)


def test_fit_similarity_returns_a_rotation_not_a_reflection_for_mirrored_points():
    rng = np.random.default_rng(2)
    source = rng.normal(size=(20, 3))
    mirrored = source * np.array([-1.0, 1.0, 1.0])
    _, rotation, _ = fit_similarity(source[None], mirrored, np.full(20, 1 / 20))
    assert np.linalg.det(rotation[0]) == pytest.approx(1.0)


def test_remove_head_pose_undoes_a_posed_canonical_face_and_reports_its_rotation():
    canonical = canonical_face_cm()
    rotation = Rotation.from_euler("YXZ", [0.2, -0.1, 0.05]).as_matrix()  # yaw, pitch, roll
    posed = _pose(canonical, rotation, 40.0, np.array([180.0, -140.0, 3.0]))  # pixels, as from the tracker
    aligned, head_rotation, residual_cm = remove_head_pose(posed, canonical)
    np.testing.assert_allclose(aligned[0], canonical, atol=1e-6)
    np.testing.assert_allclose(head_rotation[0], rotation, atol=1e-9)
    assert residual_cm[0] == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(rotation_to_pitch_yaw_roll(head_rotation)[0], [-0.1, 0.2, 0.05], atol=1e-9)


def test_non_rigid_mouth_motion_does_not_move_the_fitted_pose():
    canonical = canonical_face_cm()
    opened = canonical.copy()
    opened[[14, 17, 152, 199, 175], 1] -= 1.0  # lower lip and chin 1 cm down (none is a rigid landmark)
    aligned, head_rotation, _ = remove_head_pose(opened[None], canonical)
    np.testing.assert_allclose(head_rotation[0], np.eye(3), atol=1e-12)
    assert aligned[0, 152, 1] == pytest.approx(canonical[152, 1] - 1.0, abs=1e-9)


def test_pitch_yaw_roll_follow_the_mpeg4_signs():
    canonical = canonical_face_cm()
    for axis, expected_index in (("x", 0), ("y", 1), ("z", 2)):
        rotation = Rotation.from_euler(axis, 0.1).as_matrix()
        angles = rotation_to_pitch_yaw_roll(rotation[None])[0]
        assert angles[expected_index] == pytest.approx(0.1) and np.abs(np.delete(angles, expected_index)).max() < 1e-12
    nose = canonical[NOSE_TIP]
    pitch_down = Rotation.from_euler("x", 0.1).as_matrix() @ nose
    yaw_left = Rotation.from_euler("y", 0.1).as_matrix() @ nose
    forehead = canonical[10]
    roll_right = Rotation.from_euler("z", 0.1).as_matrix() @ forehead
    assert pitch_down[1] < nose[1]  # FAP48 + = head down: the nose goes down
    assert yaw_left[0] > nose[0]  # FAP49 + = head turns to its left (+x)
    assert roll_right[0] < forehead[0]  # FAP50 + = the top of the head tilts to its right (−x)


def test_pitch_yaw_roll_agree_with_scipy_intrinsic_yxz():
    rng = np.random.default_rng(3)
    angles = rng.uniform(-0.6, 0.6, size=(50, 3))  # yaw, pitch, roll
    matrices = Rotation.from_euler("YXZ", angles).as_matrix()
    np.testing.assert_allclose(rotation_to_pitch_yaw_roll(matrices), angles[:, [1, 0, 2]], atol=1e-9)
