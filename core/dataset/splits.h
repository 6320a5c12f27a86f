// The paper's evaluation settings as train/val/test lists of sequences.
//
// Every sequence's keyframes are split along the sequence into three contiguous parts:
// train = the first 60 %, val = the next 30 %, test = the last 10 % (so test positions are
// never next to training positions of the same trajectory). A setting names, for "pure" and
// "mix" training, which sequences contribute their train part, their val part and their
// test part. The base condition is collection time T0 with the forward camera K0 in G0.
//
//   setting  test part of                     pure trains on      mix trains on
//   SPST     G0, T0, K0                       G0 T0 K0            G0, every T, K0
//   SPDT     G0, T>=1, K0                     G0 T0 K0            G0, every T, K0
//   SPDTDC   G0, T>=1, K>=1                   G0 T0 K0            G0, every T, every K
//   DPDT     G>=1, T>=1, K0                   G0 T0 K0            G0, every T, every K
//   ALL      every sequence                   every G, T0, K0     every sequence
// Val lists are the train lists (their val parts). A setting whose test list is empty
// (DPDT with one garage) is marked unavailable.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/dataset/layout.h"

namespace camloc::dataset {

enum class Setting { kSpst, kSpdt, kSpdtdc, kDpdt, kAll };
enum class TrainingMode { kPure, kMix };
enum class Part { kTrain, kVal, kTest };

const char* SettingName(Setting s);  // "SPST", ...
const char* TrainingModeName(TrainingMode m);  // "pure", "mix"
const char* PartName(Part p);        // "train", "val", "test"
Result<Setting> ParseSetting(const std::string& name);  // case-insensitive
Result<TrainingMode> ParseTrainingMode(const std::string& name);
std::vector<Setting> AllSettings();

struct FrameRange {
  int begin = 0, end = 0;  // [begin, end) keyframe indices
  int size() const { return end - begin; }
};

struct SequenceParts {
  int frames = 0;
  FrameRange train, val, test;
};

struct SplitLists {
  std::vector<std::string> train, val, test;  // sequence names
};

struct SettingSplit {
  std::string description;
  bool available = false;
  SplitLists pure, mix;
  const SplitLists& lists(TrainingMode m) const { return m == TrainingMode::kPure ? pure : mix; }
};

struct FrameRef {
  std::string sequence;
  int frame = 0;
};

struct Splits {
  double train_fraction = 0.6, val_fraction = 0.3;  // test = the rest
  std::map<std::string, SequenceParts> sequences;
  std::map<std::string, SettingSplit> settings;  // by SettingName

  // Every (sequence, frame) of one part of a setting, in sequence then frame order.
  Result<std::vector<FrameRef>> Frames(Setting s, TrainingMode m, Part p) const;
};

// Splits for the sequences present: name -> number of frames.
Splits MakeSplits(const std::map<std::string, int>& sequence_frames, double train_fraction = 0.6,
                  double val_fraction = 0.3);
// The keyframe parts of a sequence of n frames.
SequenceParts SplitFrames(int n, double train_fraction, double val_fraction);

std::string SplitsToJson(const Splits& splits);  // stable, pretty-printed
Status WriteSplitsJson(const std::string& path, const Splits& splits);  // atomic
Result<Splits> ReadSplitsJson(const std::string& path);

}  // namespace camloc::dataset
