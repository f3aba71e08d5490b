#pragma once
// The small umbrella for code that only segments (a robot's perception node): frames, from
// files or a camera SDK's buffers, the Segmenter (made from a model file or an installed model,
// Segmenter::from_file / Segmenter::installed), the RoI tracker and the errors. A program that
// reads or makes models includes handseg/io/model_file.hpp; handseg/handseg.hpp is the whole
// library.

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"
#include "handseg/core/frame_buffers.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/segment/roi.hpp"
#include "handseg/segment/hand_tracker.hpp"
#include "handseg/segment/segmenter.hpp"
