// rigmap.Sequence, read_sequence, write_sequence: the sequence formats (retarget/sequence_io.h)
// with NumPy arrays. `values` is a view of the sequence's own matrix (no copy, writable).
#include <utility>
#include <vector>

#include "bindings.h"
#include "pipeline/sequence_options.h"
#include "rig/sequence_source.h"
#include "sequence/error.h"
#include "sequence/handedness.h"
#include "sequence/sequence_io.h"

namespace rigmap_python {

namespace {

std::vector<uint8_t> valid_from(const py::object& value, int frames) {
  if (value.is_none()) return {};
  py::array_t<bool, py::array::forcecast> flags(value);
  if (flags.ndim() != 1 || flags.shape(0) != frames) {
    throw py::value_error("valid: expected " + std::to_string(frames) + " flags, one per frame");
  }
  std::vector<uint8_t> valid(static_cast<size_t>(frames));
  for (int i = 0; i < frames; ++i) valid[static_cast<size_t>(i)] = flags.at(i) ? 1 : 0;
  return valid;
}

std::vector<int64_t> frames_from(const py::object& value, int frames) {
  std::vector<int64_t> numbers(static_cast<size_t>(frames));
  if (value.is_none()) {
    for (int i = 0; i < frames; ++i) numbers[static_cast<size_t>(i)] = i;
    return numbers;
  }
  py::array_t<int64_t, py::array::forcecast> given(value);
  if (given.ndim() != 1 || given.shape(0) != frames) {
    throw py::value_error("frames: expected " + std::to_string(frames) + " frame numbers");
  }
  for (int i = 0; i < frames; ++i) {
    numbers[static_cast<size_t>(i)] = given.at(i);
    if (i > 0 && numbers[static_cast<size_t>(i)] <= numbers[static_cast<size_t>(i) - 1]) {
      throw py::value_error("frames: expected strictly increasing frame numbers");
    }
  }
  return numbers;
}

std::shared_ptr<PySequence> make_sequence(const Eigen::MatrixXd& values,
                                          std::vector<std::string> channels,
                                          const py::object& frames, const py::object& valid,
                                          double fps) {
  if (static_cast<size_t>(values.cols()) != channels.size()) {
    throw py::value_error("values has " + std::to_string(values.cols()) + " columns but " +
                          std::to_string(channels.size()) + " channel names were given");
  }
  if (!(fps > 0)) throw py::value_error("fps: expected a frame rate > 0");
  auto s = std::make_shared<PySequence>();
  s->name = "<array>";
  s->sequence.values = values;
  s->sequence.channels = std::move(channels);
  s->sequence.frames = frames_from(frames, static_cast<int>(values.rows()));
  s->sequence.valid = valid_from(valid, static_cast<int>(values.rows()));
  s->sequence.fps = fps;
  s->sequence.format = "csv";
  return s;
}

// "auto" or a factor, as --scale takes it.
double scale_argument(const py::object& scale) {
  if (py::isinstance<py::str>(scale))
    return retarget::parse_scale(scale.cast<std::string>(), "scale");
  const double factor = scale.cast<double>();
  if (!(factor > 0)) throw py::value_error("scale: expected \"auto\" or a factor > 0");
  return factor;
}

std::shared_ptr<PySequence> read(const Path& path, double fps, const std::string& node,
                                 bool any_frame_order, const py::object& scale, bool mirror,
                                 const std::vector<std::string>& swap) {
  retarget::ReadOptions options = pipeline::default_source_read();  // as every front door
  options.scale = scale_argument(scale);
  options.mirror = mirror;
  for (const std::string& text : swap) {
    options.swap.push_back(retarget::parse_channel_swap(text, "swap"));
  }
  options.fps = fps;
  options.node = node;
  options.any_frame_order = any_frame_order;
  auto s = std::make_shared<PySequence>();
  s->name = path;
  {
    py::gil_scoped_release release;
    s->sequence = rig::load_sequence(path, options);
  }
  return s;
}

void write(const PySequence& s, const Path& path, const std::string& node, bool drop_invalid,
           const std::vector<std::string>& channels) {
  retarget::WriteOptions options;
  options.node = node;
  options.drop_invalid = drop_invalid;
  options.channels = channels;
  py::gil_scoped_release release;
  retarget::write_sequence(s.sequence, path, options);
}

}  // namespace

std::shared_ptr<PySequence> sequence_argument(const py::object& value) {
  if (py::isinstance<PySequence>(value)) return value.cast<std::shared_ptr<PySequence>>();
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    return read(value.cast<Path>(), 0.0, "", false, py::float_(1.0), false,
                {});  // as --params reads it
  }
  throw py::type_error("expected a rigmap.Sequence or the path of a sequence file");
}

std::shared_ptr<PySequence> examples_argument(const py::object& value) {
  if (py::isinstance<PySequence>(value)) return value.cast<std::shared_ptr<PySequence>>();
  auto examples = std::make_shared<PySequence>();
  examples->name = py::module_::import("os").attr("fspath")(value).cast<std::string>();
  retarget::ReadOptions any_order;
  any_order.any_frame_order = true;
  py::gil_scoped_release release;
  examples->sequence = rig::load_sequence(examples->name, any_order);
  return examples;
}

std::shared_ptr<PySequence> source_argument(const py::object& value) {
  if (py::isinstance<PySequence>(value)) return value.cast<std::shared_ptr<PySequence>>();
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    return read(value.cast<Path>(), 0.0, "", false, py::str("auto"), false, {});
  }
  throw py::type_error("expected a rigmap.Sequence or the path of a performance file");
}

void bind_sequences(py::module_& m) {
  py::class_<PySequence, std::shared_ptr<PySequence>> cls(m, "Sequence",
                                                          R"(N frames x C named channels.

A take's expression coefficients, a rig-parameter track or a file of posed examples. `values` is
N x C float64 (a view of the sequence's memory: writing into it changes the sequence; rows of
frames marked invalid hold 0), `channels` the C names, `frames` the N frame numbers (0-based,
strictly increasing, gaps allowed), `valid` N flags (False where tracking was lost), `fps` the
frame rate.)");
  cls.def(py::init(&make_sequence), py::arg("values"), py::arg("channels"),
          py::arg("frames") = py::none(), py::arg("valid") = py::none(), py::arg("fps") = 30.0,
          "A sequence from an N x C array and C channel names; frames default to 0..N-1, every "
          "frame valid.");
  cls.def_property_readonly(
      "values",
      [](py::object self) {
        auto& s = self.cast<PySequence&>().sequence;
        const py::ssize_t rows = s.values.rows(), cols = s.values.cols();
        return py::array_t<double>({rows, cols},
                                   {static_cast<py::ssize_t>(sizeof(double)),
                                    static_cast<py::ssize_t>(sizeof(double)) * rows},
                                   s.values.data(), self);
      },
      "N x C float64, the sequence's own memory (column-major; no copy). Its shape is fixed: "
      "make a new Sequence for other dimensions.");
  cls.def_property(
      "channels", [](const PySequence& s) { return s.sequence.channels; },
      [](PySequence& s, std::vector<std::string> names) {
        if (static_cast<int>(names.size()) != s.sequence.num_channels()) {
          throw py::value_error("channels: expected " + std::to_string(s.sequence.num_channels()) +
                                " names");
        }
        s.sequence.channels = std::move(names);
      },
      "The C channel names, in column order.");
  cls.def_property(
      "frames",
      [](const PySequence& s) {
        return py::array_t<int64_t>(static_cast<py::ssize_t>(s.sequence.frames.size()),
                                    s.sequence.frames.data());
      },
      [](PySequence& s, const py::object& frames) {
        s.sequence.frames = frames_from(frames, s.sequence.num_frames());
      },
      "The N frame numbers (int64, a copy).");
  cls.def_property(
      "valid",
      [](const PySequence& s) {
        py::array_t<bool> flags(s.sequence.num_frames());
        for (int i = 0; i < s.sequence.num_frames(); ++i)
          flags.mutable_at(i) = s.sequence.is_valid(i);
        return flags;
      },
      [](PySequence& s, const py::object& valid) {
        s.sequence.valid = valid_from(valid, s.sequence.num_frames());
      },
      "N flags (bool, a copy): False where tracking was lost.");
  cls.def_property(
      "fps", [](const PySequence& s) { return s.sequence.fps; },
      [](PySequence& s, double fps) {
        if (!(fps > 0)) throw py::value_error("fps: expected a frame rate > 0");
        s.sequence.fps = fps;
      },
      "Frames per second.");
  cls.def_property_readonly(
      "timecodes",
      [](const PySequence& s) {
        return py::array_t<double>(static_cast<py::ssize_t>(s.sequence.timecodes.size()),
                                   s.sequence.timecodes.data());
      },
      "Seconds of each frame (Live Link Face timecodes), or empty.");
  cls.def_property_readonly(
      "format", [](const PySequence& s) { return s.sequence.format; },
      "What it was read from: csv, livelinkface or anim.");
  cls.def_property_readonly(
      "notes", [](const PySequence& s) { return s.sequence.notes; },
      "What the reader inferred or left out (the frame rate, skipped curves).");
  cls.def_readonly("name", &PySequence::name, "The file it was read from, or \"<array>\".");
  cls.def_property_readonly("num_frames",
                            [](const PySequence& s) { return s.sequence.num_frames(); });
  cls.def_property_readonly("num_channels",
                            [](const PySequence& s) { return s.sequence.num_channels(); });
  cls.def_property_readonly(
      "num_valid", [](const PySequence& s) { return s.sequence.num_valid(); },
      "Frames not marked invalid.");
  cls.def("__len__", [](const PySequence& s) { return s.sequence.num_frames(); });
  cls.def(
      "channel",
      [](py::object self, const std::string& name) {
        auto& s = self.cast<PySequence&>().sequence;
        const int column = s.channel_index(name);
        if (column < 0) throw py::key_error("no channel '" + name + "'");
        return py::array_t<double>({static_cast<py::ssize_t>(s.values.rows())},
                                   {static_cast<py::ssize_t>(sizeof(double))},
                                   s.values.col(column).data(), self);
      },
      py::arg("name"), "The column of one channel by exact name (a view, no copy).");
  cls.def(
      "row_of_frame",
      [](const PySequence& s, int64_t frame) { return s.sequence.row_of_frame(frame); },
      py::arg("frame"), "The row of a frame number, or -1.");
  cls.def("write", &write, py::arg("path"), py::arg("node") = "rig",
          py::arg("drop_invalid") = false, py::arg("channels") = std::vector<std::string>{},
          "Writes by extension (.csv, .anim) as `rigmap convert` does: atomically, node = the "
          ".anim node, drop_invalid leaves out lost frames, channels picks (and orders) columns.");
  cls.def("__repr__", [](const PySequence& s) {
    return "<rigmap.Sequence " + s.name + ": " + std::to_string(s.sequence.num_frames()) +
           " frames x " + std::to_string(s.sequence.num_channels()) + " channels, " +
           py::repr(py::float_(s.sequence.fps)).cast<std::string>() + " fps>";
  });

  m.def("read_sequence", &read, py::arg("path"), py::arg("fps") = 0.0, py::arg("node") = "",
        py::arg("any_frame_order") = false, py::arg("scale") = "auto", py::arg("mirror") = false,
        py::arg("swap") = std::vector<std::string>(),
        R"(Reads a sequence: generic CSV, Live Link Face CSV or Maya .anim (by content, then
extension), or "builtin:performance". fps overrides the file's rate (generic CSV: 0 = 30);
node keeps one .anim node's curves; any_frame_order sorts a CSV's rows by frame (examples).
scale: the shape channels' value scale as `rigmap --scale` reads it, "auto" (0-100 -> x0.01,
OpenFace's 0-5 -> x0.2, 0-1 as written; a "scale: ..." note says what it did) or a factor (1:
as written). mirror and swap (a list of "A,B") as `rigmap --mirror` / `--swap A,B` read a
source: every left/right pair traded with yaw and roll negated, then each pair of channels traded
("mirror: " and "swap: " notes say what was done).
Raises rigmap.InputError naming the file, line and column on bad input.)");
  m.def(
      "write_sequence",
      [](const PySequence& s, const Path& path, const std::string& node, bool drop_invalid,
         const std::vector<std::string>& channels) {
        write(s, path, node, drop_invalid, channels);
      },
      py::arg("sequence"), py::arg("path"), py::arg("node") = "rig",
      py::arg("drop_invalid") = false, py::arg("channels") = std::vector<std::string>{},
      "Sequence.write as a function.");
}

}  // namespace rigmap_python
