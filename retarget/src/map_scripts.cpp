// A linear map as a Maya or Blender Python script (retarget/map_scripts.h).
#include "retarget/map_scripts.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "sequence/error.h"

namespace retarget {
namespace {

// A Python string literal.
std::string py_str(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// A Python float literal that reads back to the same double; None for no bound.
std::string py_num(double v) {
  if (!std::isfinite(v)) return "None";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

void check_pattern(const std::string& value, const std::string& placeholder,
                   const std::string& flag) {
  if (value.find(placeholder) == std::string::npos) {
    throw InputError(flag + " '" + value + "': needs " + placeholder +
                     " (one name for each entry of the map)");
  }
}

void check_not_empty(const std::string& value, const std::string& flag) {
  if (value.empty()) throw InputError(flag + ": an empty name");
}

// MAP = [(control, offset, lower, upper, [(source, weight), ...]), ...]
std::string map_data(const LinearMap& map) {
  std::string s = "# (control, offset, lower or None, upper or None, [(source, weight), ...])\n";
  s += "MAP = [\n";
  for (const MapOutput& out : map.outputs) {
    for (const MapTerm& t : out.terms) {
      if (!std::isfinite(t.weight)) {
        throw InputError("map: control '" + out.control + "': the weight of '" + t.source +
                         "' is not finite");
      }
    }
    s += "    (" + py_str(out.control) + ", " + py_num(out.offset) + ", " + py_num(out.lower) +
         ", " + py_num(out.upper) + ", [\n";
    for (const MapTerm& t : out.terms) {
      s += "        (" + py_str(t.source) + ", " + py_num(t.weight) + "),\n";
    }
    s += "    ]),\n";
  }
  return s + "]\n";
}

std::string heading(const LinearMap& map, const std::string& origin, const char* tool) {
  size_t terms = 0;
  for (const MapOutput& out : map.outputs) terms += out.terms.size();
  std::string s = "# Written by rigmap export-map from " + (origin.empty() ? "a map" : origin);
  if (!map.pose.empty()) s += " (" + map.pose + ")";
  s += ": " + std::to_string(map.outputs.size()) + " controls, " + std::to_string(terms) +
       " weights, for " + tool + ".\n";
  s += "#   control = clamp(offset + sum_k weight_k * source_k, lower, upper)\n";
  return s;
}

constexpr const char* kMayaBody = R"PY(
import re

import maya.cmds as cmds

BIG = 1e30  # the clamp node's bound on a side without one


def _ensure(node, attr, added):
    if not cmds.objExists(node):
        cmds.createNode("transform", name=node)
        added["nodes"].append(node)
    if not cmds.attributeQuery(attr, node=node, exists=True):
        cmds.addAttr(node, longName=attr, attributeType="double", keyable=True)
        added["attributes"] += 1


def _added(added):
    said = []
    if added["nodes"]:
        said.append("created the transforms " + ", ".join(added["nodes"]))
    if added["attributes"]:
        said.append("added %d attributes" % added["attributes"])
    return "; " + "; ".join(said) if said else ""


def _fresh(kind, name):
    if cmds.objExists(name):
        cmds.delete(name)
    return cmds.createNode(kind, name=name)


def build():
    added = {"nodes": [], "attributes": 0}
    for control, offset, lower, upper, terms in MAP:
        target = TARGET.format(control=control)
        target_node, target_attr = target.split(".", 1)
        _ensure(target_node, target_attr, added)
        base = PREFIX + re.sub(r"[^A-Za-z0-9_]", "_", control)
        total = _fresh("plusMinusAverage", base + "_sum")
        cmds.setAttr(total + ".operation", 1)  # sum
        index = 0
        for first in range(0, len(terms), 3):
            mul = _fresh("multiplyDivide", "%s_mul%d" % (base, first // 3))
            cmds.setAttr(mul + ".operation", 1)  # multiply
            for axis, (source, weight) in zip("XYZ", terms[first:first + 3]):
                attr = SOURCE_ATTRIBUTE.format(source=source)
                _ensure(SOURCE_NODE, attr, added)
                cmds.connectAttr(SOURCE_NODE + "." + attr, mul + ".input1" + axis)
                cmds.setAttr(mul + ".input2" + axis, weight)
                cmds.connectAttr(mul + ".output" + axis, "%s.input1D[%d]" % (total, index))
                index += 1
        cmds.setAttr("%s.input1D[%d]" % (total, index), offset)
        out = total + ".output1D"
        if lower is not None or upper is not None:
            clamp = _fresh("clamp", base + "_clamp")
            cmds.setAttr(clamp + ".minR", -BIG if lower is None else lower)
            cmds.setAttr(clamp + ".maxR", BIG if upper is None else upper)
            cmds.connectAttr(out, clamp + ".inputR")
            out = clamp + ".outputR"
        cmds.connectAttr(out, target, force=True)
    print("rigmap: %d controls driven from %s%s" % (len(MAP), SOURCE_NODE, _added(added)))


if __name__ == "__main__":
    build()
)PY";

constexpr const char* kBlenderBody = R"PY(
import bpy

MAX_EXPRESSION = 255  # Blender's limit on a driver's expression


def _quoted(name):
    return '"%s"' % name.replace("\\", "\\\\").replace('"', '\\"')


def _number(v):
    return "%.10g" % v


def _sum(terms, offset=None):
    # terms: [(weight, variable)] -> "w*v+w*v...+offset"
    parts = ["%s*%s" % (_number(w), v) for w, v in terms]
    if offset is not None:
        parts.append(_number(offset))
    return "+".join(parts).replace("+-", "-") or "0"


def _clamped(expression, lower, upper):
    if lower is not None and upper is not None:
        return "clamp(%s,%s,%s)" % (expression, _number(lower), _number(upper))
    if lower is not None:
        return "max(%s,%s)" % (expression, _number(lower))
    if upper is not None:
        return "min(%s,%s)" % (expression, _number(upper))
    return expression


def _drive(owner, path, expression, variables):
    owner.driver_remove(path)
    driver = owner.driver_add(path).driver
    driver.type = "SCRIPTED"
    for name, (obj, prop) in variables.items():
        var = driver.variables.new()
        var.name = name
        var.type = "SINGLE_PROP"
        var.targets[0].id_type = "OBJECT"
        var.targets[0].id = obj
        var.targets[0].data_path = "[%s]" % _quoted(prop)
    driver.expression = expression
    if len(driver.expression) != len(expression):
        raise RuntimeError("rigmap: a driver expression longer than Blender keeps: " + path)


def _object(name, added):
    obj = bpy.data.objects.get(name)
    if obj is None:
        obj = bpy.data.objects.new(name, None)
        bpy.context.scene.collection.objects.link(obj)
        added["objects"].append(name)
    return obj


def _added(added):
    said = []
    if added["objects"]:
        said.append("created the Empties " + ", ".join(added["objects"]))
    if added["properties"]:
        said.append("added %d custom properties" % added["properties"])
    return "; " + "; ".join(said) if said else ""


def build():
    added = {"objects": [], "properties": 0}
    target = bpy.data.objects.get(TARGET_OBJECT)
    if target is None:
        raise RuntimeError("rigmap: no object named %r (TARGET_OBJECT)" % TARGET_OBJECT)
    if SHAPE_KEYS:
        keys = target.data.shape_keys if getattr(target, "data", None) is not None else None
        blocks = keys.key_blocks if keys is not None else {}
        missing = [m[0] for m in MAP if m[0] not in blocks]
        if missing:
            raise RuntimeError("rigmap: %s has no shape key %s" % (
                TARGET_OBJECT, ", ".join(missing)))
    source = _object(SOURCE_OBJECT, added)
    for _, _, _, _, terms in MAP:
        for name, _ in terms:
            if name not in source.keys():
                source[name] = 0.0
                added["properties"] += 1
    parts = None
    for control, offset, lower, upper, terms in MAP:
        named = [(w, "v%d" % i) for i, (_, w) in enumerate(terms)]
        sources = {"v%d" % i: (source, name) for i, (name, _) in enumerate(terms)}
        expression = _clamped(_sum(named, offset), lower, upper)
        variables = sources
        if len(expression) > MAX_EXPRESSION:
            # Partial sums of as many terms as an expression holds, on the helper Empty.
            if parts is None:
                parts = _object(PARTS_OBJECT, added)
            chunks = [[]]
            for term in named:
                if chunks[-1] and len(_sum(chunks[-1] + [term])) > MAX_EXPRESSION:
                    chunks.append([])
                chunks[-1].append(term)
            variables = {}
            for c, chunk in enumerate(chunks):
                prop = "%s#%d" % (control, c)
                parts[prop] = 0.0
                _drive(parts, "[%s]" % _quoted(prop), _sum(chunk),
                       {v: sources[v] for _, v in chunk})
                variables["p%d" % c] = (parts, prop)
            total = "+".join(list(variables) + [_number(offset)]).replace("+-", "-")
            expression = _clamped(total, lower, upper)
        if SHAPE_KEYS:
            block = target.data.shape_keys.key_blocks[control]
            low = max(-10.0, lower) if lower is not None else -10.0
            high = min(10.0, upper) if upper is not None else 10.0
            if high - low < 0.01:  # a constant control: the expression clamps it
                low, high = -10.0, 10.0
            block.slider_max = 10.0
            block.slider_min = low
            block.slider_max = high
            _drive(target.data.shape_keys, "key_blocks[%s].value" % _quoted(control), expression,
                   variables)
        else:
            if control not in target.keys():
                target[control] = 0.0
                added["properties"] += 1
            _drive(target, "[%s]" % _quoted(control), expression, variables)
    print("rigmap: %d controls of %s driven from %s%s" % (
        len(MAP), TARGET_OBJECT, SOURCE_OBJECT, _added(added)))


if __name__ == "__main__":
    build()
)PY";

}  // namespace

std::string maya_script(const LinearMap& map, const MayaScriptOptions& o,
                        const std::string& origin) {
  check_not_empty(o.source_node, "--maya-source-node");
  check_pattern(o.source_attribute, "{source}", "--maya-source-attribute");
  check_pattern(o.target, "{control}", "--maya-target");
  if (o.target.find('.') == std::string::npos || o.target.front() == '.') {
    throw InputError("--maya-target '" + o.target + "': expected node.attribute");
  }
  std::string s = heading(map, origin, "Maya (maya.cmds)");
  s +=
      R"PY(# Builds a driver network from the tracker's curves to the rig's controls. Run it in the Script
# Editor's Python tab, or in mayapy after maya.standalone.initialize(); run it again to rebuild.
# Per control: multiplyDivide nodes (three terms each: input1 <- the source attribute, input2 =
# the weight), a plusMinusAverage summing them and the offset, a clamp node where the control is
# clamped; named PREFIX<control>_mul<i>, _sum, _clamp. The last output drives TARGET.
# SOURCE_NODE: the node whose attributes carry the curves (one a Live Link plug-in writes, say);
# SOURCE_ATTRIBUTE: its attribute for a curve ({source}: the curve as the model names it).
# TARGET: node.attribute of a control ({control}: the control's name). A missing node is created
# as a transform and a missing attribute added as a keyable double.
)PY";
  s += "SOURCE_NODE = " + py_str(o.source_node) + "\n";
  s += "SOURCE_ATTRIBUTE = " + py_str(o.source_attribute) + "\n";
  s += "TARGET = " + py_str(o.target) + "\n";
  s += "PREFIX = " + py_str(o.prefix) + "\n\n";
  s += map_data(map);
  s += kMayaBody;
  return s;
}

std::string blender_script(const LinearMap& map, const BlenderScriptOptions& o,
                           const std::string& origin) {
  check_not_empty(o.source_object, "--blender-source-object");
  check_not_empty(o.target_object, "--blender-object");
  check_not_empty(o.parts_object, "--blender-parts-object");
  std::string s = heading(map, origin, "Blender (bpy)");
  s +=
      R"PY(# Adds one driver per control. Run it in the Text Editor or with blender -b --python; run it
# again to rebuild. Each driver is a SCRIPTED simple expression (no Python auto-run needed) over
# variables of type SINGLE_PROP reading the custom properties of SOURCE_OBJECT, one per curve
# named as the model names it (the object is created as an Empty, and missing properties added
# at 0, when absent: key them, or let a Live Link add-on write them).
# SHAPE_KEYS True: drives the shape keys of TARGET_OBJECT's mesh named as the controls (their
# slider range set to the clamp, else Blender's -10..10); False: its custom properties (added
# when missing). A sum longer than a driver's 255 characters is split into partial sums, each
# driven likewise, kept as custom properties of the Empty PARTS_OBJECT.
)PY";
  s += "SOURCE_OBJECT = " + py_str(o.source_object) + "\n";
  s += "TARGET_OBJECT = " + py_str(o.target_object) + "\n";
  s += std::string("SHAPE_KEYS = ") + (o.shape_keys ? "True" : "False") + "\n";
  s += "PARTS_OBJECT = " + py_str(o.parts_object) + "\n\n";
  s += map_data(map);
  s += kBlenderBody;
  return s;
}

}  // namespace retarget
