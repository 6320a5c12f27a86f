#include "core/model/pair_source.h"

namespace camloc::model {

Status PairSource::Seek(int64_t index) {
  return Status::Error("this pair source cannot seek (asked for pair " + std::to_string(index) +
                       ")");
}

InMemoryPairSource::InMemoryPairSource(std::vector<TrainingPair> pairs, std::string description)
    : pairs_(std::move(pairs)), description_(std::move(description)) {}

Status InMemoryPairSource::Next(int batch, std::vector<TrainingPair>* pairs) {
  CAMLOC_CHECK(batch >= 0 && pairs != nullptr);
  if (pairs_.empty()) return Status::Error("in-memory pair source is empty");
  pairs->clear();
  pairs->reserve(batch);
  for (int i = 0; i < batch; ++i) {
    pairs->push_back(pairs_[static_cast<size_t>(next_ % Size())]);
    ++next_;
  }
  return Status::Ok();
}

Status InMemoryPairSource::Seek(int64_t index) {
  if (index < 0) return Status::Error("cannot seek to pair " + std::to_string(index));
  next_ = index;
  return Status::Ok();
}

}  // namespace camloc::model
