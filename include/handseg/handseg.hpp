#pragma once
// The umbrella header: everything a user of handseg needs.

#include "handseg/core/atomic_file.hpp"
#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"
#include "handseg/core/log.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/forest/forest.hpp"
#include "handseg/forest/forest_trainer.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/io/model_file.hpp"
