"""handseg.Frame from numpy arrays: views, conversions and errors."""

import numpy as np
import pytest

import handseg


def test_bgr_and_millimetres_are_viewed_without_a_copy(scene):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color, depth, fx=focal, color_order="bgr")
    assert np.shares_memory(frame.color, color)
    assert np.shares_memory(frame.depth, depth)
    assert frame.shape == (120, 160) and frame.fx == focal and frame.fy == focal


def test_the_frame_keeps_the_arrays_it_views_alive(scene):
    color, depth, focal, _, _ = scene
    frame = handseg.Frame(color.copy(), depth.copy(), fx=focal, color_order="bgr")
    import gc

    gc.collect()
    np.testing.assert_array_equal(frame.color, color)
    np.testing.assert_array_equal(frame.depth, depth)


def test_rgb_rgba_float_metres_and_depth_scales_give_the_same_frame(scene):
    color, depth, focal, _, _ = scene
    metres = np.where(depth == 0, np.nan, depth.astype(np.float32) / 1000.0).astype(np.float32)
    quarter_mm = (depth.astype(np.uint32) * 4).astype(np.uint16)
    rgba = np.dstack([color[:, :, ::-1], np.full(depth.shape, 255, np.uint8)])
    frames = [
        handseg.Frame(
            color[:, :, ::-1], depth, fx=focal, color_order="rgb"
        ),  # a negative-stride view
        handseg.Frame(rgba, depth, fx=focal, color_order="rgba"),
        handseg.Frame(color, metres, fx=focal, color_order="bgr"),
        handseg.Frame(color, quarter_mm, fx=focal, color_order="bgr", depth_scale=0.00025),
        handseg.Frame(color[::1, ::1], depth[:, :], fx=focal, color_order="bgr"),
    ]
    for frame in frames:
        np.testing.assert_array_equal(frame.color, color)
        np.testing.assert_array_equal(frame.depth, depth)


def test_bad_arrays_are_errors_that_say_what_is_wrong(scene):
    color, depth, focal, _, _ = scene
    with pytest.raises(handseg.Error, match="color_order must be"):
        handseg.Frame(color, depth, color_order="yuv")
    with pytest.raises(
        handseg.Error,
        match=r"H x W x 4 uint8 array for color_order 'rgba'; got shape \(120, 160, 3\)",
    ):
        handseg.Frame(color, depth, color_order="rgba")
    with pytest.raises(handseg.Error, match="depth must be an H x W uint16"):
        handseg.Frame(color, depth.astype(np.int32), color_order="bgr")
    with pytest.raises(handseg.Error, match="color is 160x120 but depth is 80x120"):
        handseg.Frame(color, depth[:, :80], color_order="bgr")
    with pytest.raises(handseg.Error, match="depth scale must be a positive"):
        handseg.Frame(color, depth, color_order="bgr", depth_scale=0.0)
    with pytest.raises(TypeError):
        handseg.Frame(color, depth)  # the color order is never guessed
    assert issubclass(handseg.Error, ValueError)


def test_what_a_new_user_gets_wrong_is_said_in_a_line(scene):
    color, depth, focal, _, _ = scene
    with pytest.raises(TypeError, match=r"color is None \(did cv2.imread fail"):
        handseg.Frame(None, depth, fx=focal, color_order="bgr")
    with pytest.raises(TypeError, match=r"depth is None"):
        handseg.Frame(color, None, fx=focal, color_order="bgr")
    with pytest.raises(TypeError, match="color_order is required: 'bgr'"):
        handseg.Frame(color, depth, fx=focal)
    with pytest.raises(TypeError, match="color must be a numpy array; got list"):
        handseg.Frame([[1, 2]], depth, fx=focal, color_order="bgr")
    for call in (
        lambda: handseg.Frame(None, depth, color_order="bgr"),
        lambda: handseg.Frame(color, depth),
    ):
        with pytest.raises(TypeError) as e:
            call()
        assert len(str(e.value).splitlines()) == 1, "one line, not pybind11's list of overloads"


def test_float_depth_in_millimetres_is_refused(scene):
    color, depth, focal, _, _ = scene
    millimetres = depth.astype(np.float32)
    with pytest.raises(handseg.Error, match="looks like millimetres; divide by 1000"):
        handseg.Frame(color, millimetres, fx=focal, color_order="bgr")
    metres = handseg.Frame(color, millimetres / 1000.0, fx=focal, color_order="bgr")
    np.testing.assert_array_equal(metres.depth, depth)
