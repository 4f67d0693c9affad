// rigmap export-map: a fitted model's linear map as a map file (text, csv) or as a Maya or
// Blender script that drives the rig live (retarget/linear_map.h, retarget/map_scripts.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "base/atomic_file.h"
#include "commands.h"
#include "retarget/linear_map.h"
#include "retarget/map_scripts.h"
#include "retarget/model_io.h"

namespace cli {

namespace {

struct ExportMapOptions {
  std::string model, output, format;
  retarget::MayaScriptOptions maya;
  retarget::BlenderScriptOptions blender;
  std::string blender_drive = "shape-keys";
};

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (std::filesystem::equivalent(a, b, ec)) return true;
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

void run_export_map(const ExportMapOptions& o, const GlobalOptions& global) {
  const retarget::MapFormat format = o.format.empty()
                                         ? retarget::map_format_for_path(o.output)
                                         : retarget::parse_map_format(o.format, "--format");
  if (same_file(o.output, o.model)) {
    throw UsageError("-o '" + o.output + "': is the model file, expected another path");
  }
  const retarget::Model model = retarget::load_model(o.model);
  retarget::LinearMap map;
  try {
    map = retarget::model_linear_map(model);
  } catch (const rigmap::InputError& e) {
    throw rigmap::InputError(o.model, 0, 0, std::string("export-map: ") + e.what());
  }
  std::string text;
  const char* kind = "";
  switch (format) {
    case retarget::MapFormat::kText:
      text = retarget::format_linear_map(map, format);
      kind = "text map";
      break;
    case retarget::MapFormat::kCsv:
      text = retarget::format_linear_map(map, format);
      kind = "csv map";
      break;
    case retarget::MapFormat::kMayaPy:
      text = retarget::maya_script(map, o.maya, o.model);
      kind = "Maya script";
      break;
    case retarget::MapFormat::kBlenderPy: {
      retarget::BlenderScriptOptions blender = o.blender;
      blender.shape_keys = o.blender_drive == "shape-keys";
      text = retarget::blender_script(map, blender, o.model);
      kind = "Blender script";
      break;
    }
  }
  rigmap::write_file_atomically(o.output, [&](std::ostream& out) { out << text; });
  const double smooth = retarget::model_smooth_seconds(o.model);
  if (smooth > 0 && !global.quiet) {
    std::fprintf(stderr,
                 "rigmap: note: %s was made with %g s of temporal smoothing; the exported map "
                 "works frame by frame, without it\n",
                 o.model.c_str(), smooth);
  }
  if (!global.quiet) {
    size_t terms = 0;
    for (const retarget::MapOutput& out : map.outputs) terms += out.terms.size();
    std::printf("%s: %s -> %s (%s: %zu controls, %zu weights)\n", o.model.c_str(),
                model.method().c_str(), o.output.c_str(), kind, map.outputs.size(), terms);
  }
}

}  // namespace

void add_export_map_command(CLI::App& app, const GlobalOptions& global) {
  auto o = std::make_shared<ExportMapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export-map",
      "Write a fitted model's map where it is linear (ridge, sparse, prior, mapping; the clamp "
      "as a clamp) as a map file that rigmap reads back, or as a Maya or Blender script that "
      "drives the rig live: control = clamp(offset + sum of weight x source curve). A kernel "
      "(rbf/poly) or SVR-kernel model is refused with the reason (exit 2)");
  cmd->add_option("model", o->model, "Model JSON (retarget --model-out)")->required();
  cmd->add_option("-o,--output", o->output,
                  "Output: .txt (Unreal's mapping-pose blocks), .csv (source,control,weight), or "
                  ".py with --format")
      ->required();
  cmd->add_option("--format", o->format,
                  "txt, csv, maya-py (a maya.cmds script: multiplyDivide/plusMinusAverage/clamp "
                  "nodes) or blender-py (a bpy script: drivers); default from -o's extension");
  cmd->add_option("--maya-source-node", o->maya.source_node,
                  "maya-py: the node whose attributes carry the tracker's curves (as a Live Link "
                  "plug-in exposes them)")
      ->capture_default_str();
  cmd->add_option("--maya-source-attribute", o->maya.source_attribute,
                  "maya-py: its attribute for a curve, {source} = the curve's name in the model")
      ->capture_default_str();
  cmd->add_option("--maya-target", o->maya.target,
                  "maya-py: node.attribute each control drives, {control} = its name (e.g. "
                  "\"{control}.translateY\" or \"CTRL_expressions.{control}\")")
      ->capture_default_str();
  cmd->add_option("--maya-prefix", o->maya.prefix, "maya-py: prefix of the network's node names")
      ->capture_default_str();
  cmd->add_option("--blender-source-object", o->blender.source_object,
                  "blender-py: the object whose custom properties, named as the curves, carry "
                  "the tracker's values")
      ->capture_default_str();
  cmd->add_option("--blender-object", o->blender.target_object,
                  "blender-py: the character's object (its mesh's shape keys, or its custom "
                  "properties, named as the controls)")
      ->capture_default_str();
  cmd->add_option("--blender-drive", o->blender_drive,
                  "blender-py: shape-keys or properties (custom properties of the object)")
      ->check(CLI::IsMember({"shape-keys", "properties"}))
      ->capture_default_str();
  cmd->add_option("--blender-parts-object", o->blender.parts_object,
                  "blender-py: the helper Empty holding partial sums of long expressions")
      ->capture_default_str();
  cmd->callback([o, &global]() { run_export_map(*o, global); });
}

}  // namespace cli
