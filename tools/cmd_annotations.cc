// `camloc-cli annotations list|export --sequence DIR`: the failure-case annotations of a
// sequence (its annotations.json, see the README, "Failure-case annotations"), listed as a table or
// exported as JSON or CSV, optionally filtered.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/annotate/annotation_json.h"
#include "core/annotate/atomic_file.h"
#include "tools/command.h"

namespace camloc::cli {
namespace {

struct Options {
  std::string sequence;
  std::string format = "json";
  std::string out;
  std::vector<std::string> tags;
  int min_severity = 0;
  bool bookmarked = false;
};

Result<annotate::AnnotationSet> Load(const Options& o) {
  const std::string path = (std::filesystem::path(o.sequence) / annotate::kAnnotationsFileName).string();
  annotate::LoadErrorKind kind;
  auto set = annotate::ReadAnnotationsFile(path, &kind);
  if (!set.ok() && kind == annotate::LoadErrorKind::kMissing) {
    std::error_code ec;
    if (!std::filesystem::is_directory(o.sequence, ec))
      return Result<annotate::AnnotationSet>::Error(o.sequence + ": not a directory (expected a sequence folder)");
    return annotate::AnnotationSet();  // no annotations yet
  }
  return set;
}

annotate::AnnotationFilter Filter(const Options& o) {
  annotate::AnnotationFilter f;
  f.any_of_tags = o.tags;
  f.min_severity = o.min_severity;
  f.bookmarked_only = o.bookmarked;
  return f;
}

void AddCommon(CLI::App* sub, Options* o) {
  sub->add_option("--sequence", o->sequence, "Sequence folder (holding annotations.json)")->required();
  sub->add_option("--tag", o->tags, "Only frames with (any of) these tags; repeatable");
  sub->add_option("--min-severity", o->min_severity, "Only frames of at least this severity (0..3)")
      ->check(CLI::Range(0, 3));
  sub->add_flag("--bookmarked", o->bookmarked, "Only bookmarked frames");
}

int List(const Options& o) {
  auto set = Load(o);
  if (!set.ok()) return Fail(set.message());
  const auto frames = set->Filtered(Filter(o));
  std::printf("%8s  %-8s  %-3s  %-40s  %s\n", "frame", "severity", "bm", "tags", "note");
  for (const auto& a : frames) {
    std::string tags;
    for (const auto& t : a.tags) tags += (tags.empty() ? "" : ", ") + t;
    std::string note = a.note;
    for (char& c : note)
      if (c == '\n') c = ' ';
    std::printf("%8lld  %-8s  %-3s  %-40s  %s\n", static_cast<long long>(a.frame), annotate::SeverityName(a.severity),
                a.bookmark ? "*" : "", tags.c_str(), note.c_str());
  }
  std::printf("%zu of %zu annotated frames\n", frames.size(), set->size());
  for (const auto& [tag, n] : set->TagCounts()) std::printf("  %-24s %d\n", tag.c_str(), n);
  return kExitOk;
}

int Export(const Options& o) {
  auto set = Load(o);
  if (!set.ok()) return Fail(set.message());
  const std::string text = o.format == "csv" ? annotate::AnnotationsToCsv(*set, Filter(o))
                                             : annotate::AnnotationsToJson(*set, Filter(o));
  if (o.out.empty() || o.out == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return kExitOk;
  }
  const Status st = annotate::WriteFileAtomic(o.out, text);
  if (!st.ok()) return Fail(st.message());
  std::fprintf(stderr, "wrote %s (%zu frames)\n", o.out.c_str(), set->Filtered(Filter(o)).size());
  return kExitOk;
}

CommandRegistrar registrar("annotations", 70, [](CLI::App& app) {
  app.description("List or export the failure-case annotations of a sequence (annotations.json)");
  app.require_subcommand(1);
  auto opts = std::make_shared<Options>();
  auto mode = std::make_shared<std::string>();
  CLI::App* list = app.add_subcommand("list", "Print the annotated frames and the tag counts");
  AddCommon(list, opts.get());
  CLI::App* exp = app.add_subcommand("export", "Write the annotations as JSON (same schema) or CSV");
  AddCommon(exp, opts.get());
  exp->add_option("--format", opts->format, "json or csv")->check(CLI::IsMember({"json", "csv"}));
  exp->add_option("--out", opts->out, "Output file (default: standard output)");
  return [opts, list, exp]() {
    if (list->parsed()) return List(*opts);
    if (exp->parsed()) return Export(*opts);
    return static_cast<int>(kExitUsage);
  };
});

}  // namespace
}  // namespace camloc::cli
