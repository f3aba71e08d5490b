"""Hand segmentation on RGB-D images with a random forest (docs/python.md).

    import handseg
    frame = handseg.Frame(color, depth, fx=525.0, color_order="bgr")   # numpy arrays
    segmenter = handseg.Segmenter()                                    # the default model
    mask = segmenter.mask(frame)                                       # H x W uint8, 255 hand

The scikit-learn estimator is handseg.sklearn.RandomForestClassifier.
"""

from ._handseg import (  # noqa: F401
    Error,
    Frame,
    HandTracker,
    Model,
    Segmenter,
    TabularModel,
    default_model_path,
    installed_model_names,
    load_model,
    train_forest,
)

__all__ = [
    "Error",
    "Frame",
    "HandTracker",
    "Model",
    "Segmenter",
    "TabularModel",
    "default_model_path",
    "installed_model_names",
    "load_model",
    "train_forest",
]
