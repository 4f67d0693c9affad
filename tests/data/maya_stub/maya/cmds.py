# A small stand-in for maya.cmds in rigmap's tests: it records the calls a script makes
# (createNode, addAttr, setAttr, connectAttr, expression, delete) in `log` and evaluates the
# dependency graph those calls build when an attribute is read (getAttr), for the node types a
# rigmap export-map script uses: transform (stored attributes), multiplyDivide (multiply),
# plusMinusAverage (sum of input1D[i]) and clamp (R, G, B). Like Maya, it refuses an attribute a
# node does not have, a second connection to a plug without force, and setAttr on a connected plug.
import re

log = []
_nodes = {}  # name -> {"type": str, "values": {attr: float}, "added": set(attrs)}
_inputs = {}  # destination plug -> source plug

_OUTPUTS = {
    "multiplyDivide": {"outputX", "outputY", "outputZ"},
    "plusMinusAverage": {"output1D"},
    "clamp": {"outputR", "outputG", "outputB"},
    "transform": set(),
}
_INPUTS = {
    "multiplyDivide": {"operation", "input1X", "input1Y", "input1Z", "input2X", "input2Y",
                       "input2Z"},
    "plusMinusAverage": {"operation"},
    "clamp": {"minR", "minG", "minB", "maxR", "maxG", "maxB", "inputR", "inputG", "inputB"},
    "transform": {"translateX", "translateY", "translateZ", "rotateX", "rotateY", "rotateZ",
                  "scaleX", "scaleY", "scaleZ", "visibility"},
}
_DEFAULTS = {"operation": 1.0, "scaleX": 1.0, "scaleY": 1.0, "scaleZ": 1.0, "visibility": 1.0}


def reset():
    del log[:]
    _nodes.clear()
    _inputs.clear()


def _split(plug):
    if "." not in plug:
        raise RuntimeError("No attribute given in %r" % plug)
    node, attr = plug.split(".", 1)
    if node not in _nodes:
        raise RuntimeError("No object matches name: %s" % node)
    if not _has(node, attr):
        raise RuntimeError("No attribute %r on %s (%s)" % (attr, node, _nodes[node]["type"]))
    return node, attr


def _has(node, attr):
    n = _nodes[node]
    kind = n["type"]
    if attr in n["added"] or attr in _INPUTS[kind] or attr in _OUTPUTS[kind]:
        return True
    return kind == "plusMinusAverage" and re.fullmatch(r"input1D\[\d+\]", attr) is not None


def objExists(name):
    node = name.split(".", 1)[0]
    if node not in _nodes:
        return False
    return "." not in name or _has(node, name.split(".", 1)[1])


def createNode(kind, name=None, **kwargs):
    if kind not in _INPUTS:
        raise RuntimeError("the stub does not know node type %r" % kind)
    if not name:
        name = kind + "1"
    base, i = name, 1
    while name in _nodes:  # Maya renames a clash
        name = "%s%d" % (base, i)
        i += 1
    _nodes[name] = {"type": kind, "values": {}, "added": set()}
    log.append(("createNode", kind, name))
    return name


def nodeType(name):
    return _nodes[name]["type"]


def delete(*names):
    for name in names:
        if name not in _nodes:
            raise RuntimeError("No object matches name: %s" % name)
        del _nodes[name]
        for dst, src in list(_inputs.items()):
            if dst.split(".", 1)[0] == name or src.split(".", 1)[0] == name:
                del _inputs[dst]
        log.append(("delete", name))


def attributeQuery(attr, node=None, exists=False, **kwargs):
    if not exists:
        raise RuntimeError("the stub only answers attributeQuery(exists=True)")
    if node not in _nodes:
        raise RuntimeError("No object matches name: %s" % node)
    return _has(node, attr)


def addAttr(node, longName=None, attributeType="double", keyable=False, defaultValue=0.0,
            **kwargs):
    if node not in _nodes:
        raise RuntimeError("No object matches name: %s" % node)
    if _has(node, longName):
        raise RuntimeError("Attribute %r already exists on %s" % (longName, node))
    _nodes[node]["added"].add(longName)
    _nodes[node]["values"][longName] = float(defaultValue)
    log.append(("addAttr", node, longName, attributeType))


def setAttr(plug, value, **kwargs):
    node, attr = _split(plug)
    if plug in _inputs:
        raise RuntimeError("The attribute %r is connected and cannot be set" % plug)
    if attr in _OUTPUTS[_nodes[node]["type"]]:
        raise RuntimeError("The attribute %r is an output" % plug)
    _nodes[node]["values"][attr] = float(value)
    log.append(("setAttr", plug, float(value)))


def connectAttr(source, destination, force=False, **kwargs):
    _split(source)
    _split(destination)
    if destination in _inputs and not force:
        raise RuntimeError("%s is already connected to %s" % (_inputs[destination], destination))
    _inputs[destination] = source
    log.append(("connectAttr", source, destination))


def listConnections(plug, source=True, destination=False, plugs=True, **kwargs):
    return [_inputs[plug]] if source and plug in _inputs else []


def expression(string=None, name=None, **kwargs):
    log.append(("expression", name, string))
    raise RuntimeError("the stub records expressions but does not evaluate them")


def getAttr(plug, _depth=0):
    if _depth > 1000:
        raise RuntimeError("a cycle in the graph at %s" % plug)
    node, attr = _split(plug)
    if plug in _inputs:
        return getAttr(_inputs[plug], _depth + 1)
    n = _nodes[node]
    kind = n["type"]

    def value(a):
        p = node + "." + a
        if p in _inputs:
            return getAttr(_inputs[p], _depth + 1)
        return n["values"].get(a, _DEFAULTS.get(a, 0.0))

    if attr in _OUTPUTS[kind]:
        if kind == "multiplyDivide":
            if value("operation") != 1:
                raise RuntimeError("the stub's multiplyDivide only multiplies")
            axis = attr[-1]
            return value("input1" + axis) * value("input2" + axis)
        if kind == "plusMinusAverage":
            if value("operation") != 1:
                raise RuntimeError("the stub's plusMinusAverage only sums")
            indices = set()
            for a in n["values"]:
                m = re.fullmatch(r"input1D\[(\d+)\]", a)
                if m:
                    indices.add(int(m.group(1)))
            for dst in _inputs:
                m = re.fullmatch(re.escape(node) + r"\.input1D\[(\d+)\]", dst)
                if m:
                    indices.add(int(m.group(1)))
            return sum(value("input1D[%d]" % i) for i in sorted(indices))
        if kind == "clamp":
            c = attr[-1]
            x, lo, hi = value("input" + c), value("min" + c), value("max" + c)
            return lo if x < lo else hi if x > hi else x
    return value(attr)
