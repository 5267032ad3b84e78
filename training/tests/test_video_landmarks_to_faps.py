import numpy as np
import pytest

from speechface_training.video.head_pose import canonical_face_cm
from speechface_training.video.landmarks_to_faps import (
    EYEBALL_RADIUS_CM,
    PREPARED_FAP_IDS,
    landmarks_to_faps,
    translation_fap_table,
)
from speechface_training.video.neutral import measure_fapu_cm

NEUTRAL = canonical_face_cm()
FAPU = measure_fapu_cm(NEUTRAL)


def _faps_of(moved: np.ndarray, head_rad=(0.0, 0.0, 0.0)) -> dict[int, float]:
    values = landmarks_to_faps(moved[None], NEUTRAL, FAPU, np.asarray([head_rad]))[0]
    return dict(zip(PREPARED_FAP_IDS, values.tolist(), strict=True))


def _moved(landmark: int, delta_cm) -> np.ndarray:
    face = NEUTRAL.copy()
    face[landmark] += np.asarray(delta_cm)
    return face


def test_the_neutral_face_gives_all_zero_faps():
    assert max(abs(value) for value in _faps_of(NEUTRAL).values()) == pytest.approx(0.0, abs=1e-6)


def test_the_required_faps_are_all_prepared():
    required = {3, *range(4, 14), 16, 17, *range(51, 61), *range(31, 37), *range(19, 23), 48, 49, 50}
    assert required <= set(PREPARED_FAP_IDS)


def test_the_fdp_table_uses_the_high_confidence_landmarks():
    table = translation_fap_table()
    assert table[3][0] == 152 and table[4][0] == 13 and table[5][0] == 14  # chin, inner lip middles
    assert table[53][0] == 291 and table[54][0] == 61  # outer lip corners (left = 291)
    assert table[19][0] == 386 and table[20][0] == 159  # upper lids (left = 386)
    assert table[31][0] == 336 and table[32][0] == 107  # inner brows


def test_the_chin_half_a_mns_down_is_open_jaw_512():
    faps = _faps_of(_moved(152, [0.0, -0.5 * FAPU["MNS0"], 0.0]))
    assert faps[3] == pytest.approx(512.0, rel=1e-6)


def test_open_jaw_is_unidirectional_and_clamps_at_zero():
    assert _faps_of(_moved(152, [0.0, 0.3, 0.0]))[3] == 0.0


def test_an_opening_mouth_lowers_fap5_and_fap4_goes_negative_when_the_upper_lip_rises():
    faps = _faps_of(_moved(14, [0.0, -0.2, 0.0]))
    assert faps[5] == pytest.approx(-1024 * 0.2 / FAPU["MNS0"], rel=1e-6)
    assert _faps_of(_moved(13, [0.0, 0.1, 0.0]))[4] < 0


def test_lip_corners_stretching_outward_give_positive_stretch_faps_on_both_sides():
    wide = NEUTRAL.copy()
    wide[291, 0] += 0.25 * FAPU["MW0"]  # left corner toward +x
    wide[61, 0] -= 0.25 * FAPU["MW0"]  # right corner toward −x
    faps = _faps_of(wide)
    assert faps[53] == pytest.approx(256.0, rel=1e-6)  # the CANDIDE-3 example of NOTES.md §2
    assert faps[54] == pytest.approx(256.0, rel=1e-6)


def test_lower_lip_pushed_forward_is_positive_fap16():
    assert _faps_of(_moved(14, [0.0, 0.0, 0.1]))[16] == pytest.approx(1024 * 0.1 / FAPU["MNS0"], rel=1e-6)


def test_closing_upper_lids_by_one_irisd_is_fap19_1024():
    closed = NEUTRAL.copy()
    closed[386, 1] -= FAPU["IRISD0"]
    closed[159, 1] -= FAPU["IRISD0"]
    faps = _faps_of(closed)
    assert faps[19] == pytest.approx(1024.0, rel=1e-6) and faps[20] == pytest.approx(1024.0, rel=1e-6)


def test_raised_brows_are_positive_in_ens():
    faps = _faps_of(_moved(336, [0.0, 0.1 * FAPU["ENS0"], 0.0]))
    assert faps[31] == pytest.approx(102.4, rel=1e-6) and faps[32] == pytest.approx(0.0, abs=1e-6)


def test_head_rotation_becomes_faps_48_to_50_in_1e5_rad():
    faps = _faps_of(NEUTRAL, head_rad=(0.01, -0.02, 0.03))
    assert (faps[48], faps[49], faps[50]) == pytest.approx((1000.0, -2000.0, 3000.0), rel=1e-5)


def test_irises_moving_to_the_face_left_give_positive_yaw_for_both_eyes():
    gaze_left = NEUTRAL.copy()
    gaze_left[[473, 468], 0] += 0.1 * EYEBALL_RADIUS_CM
    faps = _faps_of(gaze_left)
    expected = np.arcsin(0.1) * 1e5
    assert faps[23] == pytest.approx(expected, rel=1e-5) and faps[24] == pytest.approx(expected, rel=1e-5)
    assert faps[25] == pytest.approx(0.0, abs=1e-3)


def test_frames_without_a_face_stay_nan_and_are_not_filled():
    frames = np.stack([NEUTRAL, np.full_like(NEUTRAL, np.nan)])
    faps = landmarks_to_faps(frames, NEUTRAL, FAPU, np.array([[0.0, 0.0, 0.0], [np.nan] * 3]))
    assert faps.shape == (2, len(PREPARED_FAP_IDS)) and faps.dtype == np.float32
    assert np.isfinite(faps[0]).all() and np.isnan(faps[1]).all()


def test_an_unmeasurable_fap_is_refused_with_its_number():
    with pytest.raises(ValueError, match="FAP 43"):
        landmarks_to_faps(NEUTRAL[None], NEUTRAL, FAPU, np.zeros((1, 3)), fap_ids=(3, 43))
