#pragma once
// A small model trained on two generated sessions of two 128x96 frames each, written to a
// temporary folder, for test suites that share one (created in SetUpTestSuite).

#include <cstdint>
#include <string>
#include <vector>

#include "handseg/io/dataset.hpp"
#include "handseg/pipeline/train_model.hpp"
#include "support/generated_sessions.hpp"
#include "support/temporary_folder.hpp"

namespace handseg::testing {

/// 8 trees of depth 10 on 200 skin and 200 other points per image: seconds to train.
inline ModelTrainingOptions small_model_options() {
  ModelTrainingOptions o;
  o.forest.trees = 8;
  o.forest.max_depth = 10;
  o.points.skin = o.points.non_skin = 200;
  return o;
}

struct SmallTrainedModel {
  /// The sessions of seeds first_seed and first_seed + 1, trained with `options`.
  SmallTrainedModel(const std::string& name, std::uint64_t first_seed,
                    const ModelTrainingOptions& options)
      : folder(name) {
    write_generated_sessions(folder.path(), 2, 2, first_seed, 128, 96);
    const std::vector<Session> sessions = open_dataset(folder.path());
    model = train_model(sessions, options);
    frame = sessions[0].read_frame(sessions[0].frames[0]);
  }

  TemporaryFolder folder;
  Model model;
  Frame frame;  // the first session's first frame
};

}  // namespace handseg::testing
