"""handseg.Segmenter from Python against the library's own tool on the same frame."""

import pathlib
import subprocess
import threading

import cv2
import numpy as np
import pytest

import handseg


@pytest.fixture(scope="module")
def segmenter():
    return handseg.Segmenter(threads=2)


def test_the_mask_equals_the_tools_mask_for_the_same_frame(
    scene, cli, segmenter, tmp_path
):
    color, depth, focal, color_path, depth_path = scene
    subprocess.run(
        [
            cli,
            "segment",
            str(color_path),
            str(depth_path),
            "--focal",
            str(focal),
            "--out",
            str(tmp_path),
        ],
        check=True,
        capture_output=True,
    )
    tool_mask = cv2.imread(str(next(tmp_path.glob("*_mask.png"))), cv2.IMREAD_UNCHANGED)
    mask = segmenter.mask(
        handseg.Frame(color, depth, fx=focal, color_order="bgr"), exact=True
    )
    assert mask.dtype == np.uint8 and mask.shape == depth.shape
    assert (
        np.count_nonzero(mask) > 0
    ), "a test that can fail: the default model marks part of the hand"
    np.testing.assert_array_equal(mask, tool_mask)


def same_in(roi_votes, votes, depth, area, segmenter):
    """A RoI's votes are the whole frame's there; with a no-depth forest only on the pixels with
    depth, since a pixel without depth is anchored on the hand pixels of the RoI alone.
    """
    if segmenter.model.has_no_depth_forest:
        valid = depth[area] > 0
        assert np.count_nonzero(valid) > 0
        np.testing.assert_array_equal(roi_votes[area][valid], votes[area][valid])
    else:
        np.testing.assert_array_equal(roi_votes[area], votes[area])


def test_votes_mask_and_probabilities_agree(scene, segmenter):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    votes = segmenter.votes(frame)
    threshold = segmenter.model.threshold
    assert votes.max() <= segmenter.trees and np.count_nonzero(votes) > 0
    exact = np.where(votes > threshold, 255, 0).astype(np.uint8)
    np.testing.assert_array_equal(segmenter.mask(frame, exact=True), exact)
    np.testing.assert_array_equal(
        segmenter.mask(frame, threshold=10, exact=True),
        np.where(votes > 10, 255, 0).astype(np.uint8),
    )
    coarse = segmenter.mask(
        frame
    )  # coarse to fine: at most a few boundary pixels differ
    assert np.count_nonzero(coarse != exact) <= exact.size // 100
    # The early exit is the caller's: exactly settled, or refused out of [0, 0.5).
    settled = segmenter.mask(frame, exit_risk=0.0)
    assert np.count_nonzero(settled != exact) <= exact.size // 100
    with pytest.raises(handseg.Error, match="early exit's risk is 0.5"):
        segmenter.mask(frame, exit_risk=0.5)
    np.testing.assert_allclose(
        segmenter.probabilities(frame), votes / np.float32(segmenter.trees), rtol=1e-6
    )
    # A region the RoI cuts counts by its pixels inside; with every region kept, the RoI's votes
    # are the whole frame's.
    roi = (40, 30, 60, 50)
    roi_votes = segmenter.votes(frame, roi=roi, min_hand_cm2=0)
    assert (
        np.count_nonzero(roi_votes[:30]) == 0
        and np.count_nonzero(roi_votes[:, :40]) == 0
    )
    every_region = segmenter.votes(frame, min_hand_cm2=0)
    same_in(roi_votes, every_region, depth, (slice(30, 80), slice(40, 100)), segmenter)
    assert np.all(votes <= every_region) and np.count_nonzero(votes != every_region) > 0, (
        "a region too small for a hand loses its votes"
    )


def test_the_no_depth_anchor_only_lowers_votes_without_depth(scene, segmenter):
    color, depth, focal, _, _ = scene
    depth = depth.copy()
    depth[: depth.shape[0] // 2] = 0  # the top half without depth
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    anchored = segmenter.votes(frame)
    every = segmenter.votes(frame, no_depth_anchor_cm2=0)
    assert np.all(every >= anchored)
    np.testing.assert_array_equal(every[depth > 0], anchored[depth > 0])
    tracker = handseg.HandTracker(segmenter, no_depth_anchor_cm2=0)
    np.testing.assert_array_equal(tracker.track(frame)["votes"], every)
    with pytest.raises(handseg.Error, match="no-depth anchor"):
        segmenter.mask(frame, no_depth_anchor_cm2=-1)


def test_threads_calling_one_segmenter_get_the_same_votes(scene, segmenter):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    expected = segmenter.votes(frame)
    results = [None] * 4

    def run(i):
        results[i] = segmenter.votes(frame)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


def test_feature_values_are_the_models_columns(scene, segmenter):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    model = segmenter.model
    values = model.feature_values(frame, np.array([[80, 60], [10, 5]]))
    assert values.shape == (2, len(model.feature_names)) and values.dtype == np.float32
    # A color feature of the thesis's layout (3.21) is the pixel's own value: R of RGB at (0, 0).
    names = model.feature_names
    if "RGB R (0,0)" in names:
        assert values[0, names.index("RGB R (0,0)")] == pytest.approx(color[60, 80, 2])
    with pytest.raises(
        handseg.Error, match=r"pixel \(200, 5\) is outside the 160x120 frame"
    ):
        model.feature_values(frame, np.array([[200, 5]]))


def test_a_depth_model_needs_the_focal_length(scene, segmenter):
    color, depth, _, _, _ = scene
    with pytest.raises(
        handseg.Error,
        match=r"focal length is unknown.*give handseg.Frame\(color, depth, fx=\.\.\.\)",
    ):
        segmenter.votes(handseg.Frame(color, depth, color_order="bgr"))


def test_models_load_save_and_pickle(tmp_path, segmenter):
    import pickle

    model = handseg.load_model()
    assert pathlib.Path(handseg.default_model_path()).exists()
    assert model.kind == "hand" and model.uses_depth and model.trees == segmenter.trees
    path = tmp_path / "copy.model"
    model.save(str(path))
    assert handseg.load_model(str(path)).to_bytes() == model.to_bytes()
    assert pickle.loads(pickle.dumps(model)).to_bytes() == model.to_bytes()
    with pytest.raises(handseg.Error, match="missing.model"):
        handseg.load_model(str(tmp_path / "missing.model"))


def test_the_models_color_balance_and_smoothing_are_the_ones_it_describes():
    for name in ("default", "realtime"):
        model = handseg.load_model(name)
        described = model.describe()
        if model.color_constancy is None:
            assert "colors balanced" not in described
        else:
            assert 1 <= model.color_constancy <= 16
            assert f"shades of gray, p {model.color_constancy:.1f}" in described
        if model.color_smoothing == 0:
            assert "colors smoothed" not in described
        else:
            assert 0 < model.color_smoothing <= 16
            assert f"Gaussian, sigma {model.color_smoothing:.2f} px" in described


def test_a_depth_further_off_its_color_is_moved_back_into_the_models_registration(segmenter):
    low_x, high_x, low_y, high_y = segmenter.model.depth_registration
    assert low_x <= high_x and low_y <= high_y
    assert f"{low_x}..{high_x} px right" in segmenter.model.describe()
    # A textured wall at 2 m with a box at 0.8 m, its depth `dx` px right of its color.
    rng = np.random.default_rng(7)
    color = rng.integers(90, 110, size=(480, 640, 3), dtype=np.uint8)
    color[150:330, 200:420] = (120, 150, 210)

    def frame(dx):
        depth = np.full((480, 640), 2000, np.uint16)
        depth[150:330, 200 + dx : 420 + dx] = 800
        return handseg.Frame(color, depth, fx=525, color_order="bgr")

    assert segmenter.registration_shift(frame(0)) == (0, 0), "depth within it is left"
    assert segmenter.registration_shift(frame(high_x + 4)) == (-4, 0)


def test_the_hand_tracker_segments_the_previous_hands_roi(scene, segmenter):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    tracker = handseg.HandTracker(segmenter, full_every=0, min_hand_cm2=0)
    first = tracker.track(frame)
    assert first["area"] is None, "the first frame is segmented whole"
    np.testing.assert_array_equal(
        first["mask"], segmenter.mask(frame, exact=True, min_hand_cm2=0)
    )
    assert (
        first["hand"] is not None
    ), "a test that can fail: the default model finds the hand"
    second = tracker.track(frame)
    x, y, w, h = second["area"]
    hx, hy, hw, hh = first["hand"]
    assert (
        x <= hx and y <= hy and x + w >= hx + hw and y + h >= hy + hh
    ), "the area holds the last hand's RoI"
    same_in(
        second["votes"],
        segmenter.votes(frame, min_hand_cm2=0),
        depth,
        (slice(y, y + h), slice(x, x + w)),
        segmenter,
    )
    assert np.count_nonzero(second["votes"][:y]) == 0
    tracker.reset()
    assert tracker.track(frame)["area"] is None
    mask_only = handseg.HandTracker(
        segmenter, full_every=0, votes=False, exact=True, min_hand_cm2=0
    )
    coarse = handseg.HandTracker(segmenter, full_every=0, votes=False, min_hand_cm2=0)
    for expected in (first, second):
        out = mask_only.track(frame)
        assert out["votes"] is None
        assert out["area"] == expected["area"]
        np.testing.assert_array_equal(out["mask"], expected["mask"])
        fast = coarse.track(frame)
        # The fast mask may differ on a few boundary pixels, and the RoI around it by as many.
        if expected["area"] is None:
            assert fast["area"] is None
        else:
            assert max(abs(a - b) for a, b in zip(fast["area"], expected["area"])) <= 4
        assert (
            np.count_nonzero(fast["mask"] != expected["mask"])
            <= expected["mask"].size // 100
        )


def test_a_model_with_extractors_of_another_program_is_refused_naming_them():
    seed = (
        pathlib.Path(__file__).resolve().parents[2]
        / "fuzz"
        / "corpus"
        / "model"
        / "hand_with_extractor.model"
    )
    with pytest.raises(
        handseg.Error,
        match="the extractor 'brightness' \\(version 1\\), which this program does not provide",
    ):
        handseg.load_model(str(seed))


def test_installed_models_load_by_name(scene):
    color, depth, focal, _, _ = scene
    assert handseg.installed_model_names() == ["default", "realtime"]
    realtime = handseg.load_model("realtime")
    assert realtime.trees == 30 and len(realtime.feature_names) == 150
    assert realtime.has_no_depth_forest
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    assert np.count_nonzero(handseg.Segmenter(realtime).mask(frame)) > 0
    with pytest.raises(handseg.Error, match="realtim"):
        handseg.load_model("realtim")


def test_a_segmenter_takes_a_model_name_or_path_wherever_a_model_goes(scene, tmp_path):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    by_name = handseg.Segmenter("realtime")
    assert by_name.trees == 30
    path = tmp_path / "realtime.model"
    handseg.load_model("realtime").save(str(path))
    np.testing.assert_array_equal(
        handseg.Segmenter(path).mask(frame), by_name.mask(frame)
    )  # os.PathLike
    np.testing.assert_array_equal(
        handseg.Segmenter(str(path)).mask(frame), by_name.mask(frame)
    )
    with pytest.raises(
        handseg.Error,
        match=r"model must be a handseg.Model, a model file's path or an installed "
        r"model's name \('default', 'realtime'\); got int",
    ):
        handseg.Segmenter(5)


def test_the_tracker_does_not_follow_a_region_too_small_for_a_hand(scene, segmenter):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    first = handseg.HandTracker(segmenter, full_every=0).track(frame)
    assert first["hand"] is not None and first["confident"] and first["hand_cm2"] > 0
    assert 0.5 < first["valid_depth"] <= 1 and not first["depth_missing"]
    picky = handseg.HandTracker(
        segmenter, full_every=0, min_hand_cm2=first["hand_cm2"] * 2
    )
    assert not picky.track(frame)["confident"]
    assert (
        picky.track(frame)["area"] is None
    ), "nothing confident to follow: the whole frame again"


def test_another_thread_rewriting_the_depth_cannot_crash_a_call(scene, segmenter):
    import threading

    color, depth, focal, _, _ = scene
    mine = depth.copy()
    frame = handseg.Frame(color, mine, fx=focal, color_order="bgr")
    assert np.shares_memory(
        frame.depth, mine
    ), "the frame views the array another thread rewrites"
    stop = threading.Event()

    def rewrite():
        rng = np.random.default_rng(1)
        while not stop.is_set():
            mine[:] = rng.integers(0, 65535, size=mine.shape, dtype=np.uint16)

    writer = threading.Thread(target=rewrite)
    writer.start()
    try:
        for _ in range(20):
            assert segmenter.votes(frame).shape == depth.shape
    finally:
        stop.set()
        writer.join()


def test_one_tracker_called_from_two_threads_takes_turns(scene, segmenter):
    import threading

    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    tracker = handseg.HandTracker(segmenter, votes=False, exact=True)
    masks, errors = [], []

    def track():
        try:
            for _ in range(6):
                masks.append(tracker.track(frame)["mask"])
        except Exception as e:  # noqa: BLE001 - the test reports whatever went wrong
            errors.append(e)

    threads = [threading.Thread(target=track) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(masks) == 12
    whole = segmenter.mask(frame, exact=True)
    assert all(np.count_nonzero(m) <= np.count_nonzero(whole) for m in masks)


def test_hostile_arguments_are_clear_errors(scene, segmenter):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    huge = (0, 0, 2**31 - 1, 2**31 - 1)
    np.testing.assert_array_equal(
        segmenter.votes(frame, roi=huge), segmenter.votes(frame)
    )
    np.testing.assert_array_equal(
        segmenter.mask(frame, roi=huge), segmenter.mask(frame)
    )
    realtime = handseg.Segmenter("realtime")
    with pytest.raises(handseg.Error, match="more than the model's 30 trees"):
        realtime.filtered(frame, np.full(depth.shape, 255, np.uint8))
    with pytest.raises(handseg.Error, match=r"pixel \(4294967301, 5\) is outside"):
        segmenter.model.feature_values(
            frame, np.array([[2**32 + 5, 5]], dtype=np.int64)
        )


def test_frames_of_read_only_or_impossible_arrays(scene):
    color, depth, focal, _, _ = scene
    frozen = np.frombuffer(color.tobytes(), dtype=np.uint8).reshape(
        color.shape
    )  # a bytes object's memory
    frame = handseg.Frame(frozen, depth, fx=focal, color_order="bgr")
    assert not frame.color.flags.writeable and not frame.depth.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        frame.color[0, 0, 0] = 1
    tall = np.lib.stride_tricks.as_strided(
        np.zeros((1, 1, 3), np.uint8), shape=(2**32 + 2, 1, 3), strides=(0, 3, 1)
    )
    tall_depth = np.lib.stride_tricks.as_strided(
        np.zeros((1, 1), np.uint16), shape=(2**32 + 2, 1), strides=(0, 2)
    )
    with pytest.raises(handseg.Error, match="exceeds 16384 pixels a side"):
        handseg.Frame(tall, tall_depth, fx=focal, color_order="bgr")


def test_a_warmed_up_tracker_segments_its_first_frame_as_the_next(scene, segmenter):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    cold = handseg.HandTracker(segmenter, votes=False)
    warm = handseg.HandTracker(segmenter, votes=False)
    warm.warm_up(160, 120)
    first = warm.track(frame)
    np.testing.assert_array_equal(first["mask"], cold.track(frame)["mask"])
    assert (
        first["area"] is None
    ), "the warm-up is no frame of the stream: the first is still segmented whole"
    with pytest.raises(handseg.Error, match="warm-up for a 0x120 frame"):
        warm.warm_up(0, 120)
