#include "adjust_flags.h"

namespace cli {

void add_adjust_flags(CLI::App* cmd, AdjustFlags& flags, bool on_apply) {
  const std::string combine =
      on_apply ? " Laid over the model's saved adjustments key by key (the keys given win)."
               : " Saved in --model-out's model; `apply` applies them.";
  cmd->add_option("--adjust", flags.adjust,
                  "After the model, per output: OUTPUT:KEY=VALUE,... with gain, offset, min, max "
                  "(none = no bound) and curve=IN:OUT;IN:OUT;... (points sorted by input); "
                  "y' = curve(clamp(gain*y + offset, min, max)). Repeatable; docs/adjustments.md." +
                      combine)
      ->allow_extra_args(false);
  cmd->add_option("--adjustments", flags.file,
                  "A JSON file of adjustments: {\"OUTPUT\": {\"gain\", \"offset\", \"min\", "
                  "\"max\", \"curve\": [[in, out], ...]}}; --adjust's keys win over it." +
                      combine);
  if (on_apply) {
    cmd->add_flag("--clear-adjustments", flags.clear,
                  "Drop the model's saved adjustments: only --adjust/--adjustments apply");
  }
}

retarget::AdjustmentSpec adjustment_spec(const AdjustFlags& flags) {
  retarget::AdjustmentSpec spec;
  if (!flags.file.empty()) spec = retarget::read_adjustments_file(flags.file);
  for (const std::string& text : flags.adjust) spec.append(retarget::parse_adjust_flag(text));
  return spec;
}

}  // namespace cli
