#!/usr/bin/env python3
"""Writes the malformed-preset corpus of tests/data/bad/ and its manifest.json.

Each case is a small, deliberate defect applied to one valid version-2 preset (BASE below,
a campfire-like graph using most node types). The manifest says, for each file, what it
covers and which substrings the refusal message must contain (case-insensitive; a list
means "any of these"): the JSON path or node id, and the problem. The bad-input test adds
the file name itself. Big cases (60 MB, 100,000-deep nesting, 100,000-node chains) are
described by generator specs and written into the build directory at test time.

Run from anywhere: python3 tests/data/bad/make_corpus.py
"""
import copy
import json
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
RUNTIME = os.path.join(HERE, "runtime")

BASE = {
    "format": "pyrograph-preset",
    "version": 2,
    "name": "corpus-base",
    "description": "A valid campfire-like graph that every bad case damages in one place.",
    "nodes": [
        {"id": "emitter1", "type": "emitter", "muted": False,
         "params": {"shape": "disc", "size": [0.3, 0.05, 0.3], "vorton_rate": 200.0, "tracer_rate": 8000.0,
                    "temperature": 900.0, "fuel": 0.6, "velocity": [0.0, 0.8, 0.0]}},
        {"id": "shape1", "type": "initial_shape", "muted": False,
         "params": {"kind": "hot_ball", "vortons": 64, "tracers": 512}},
        {"id": "merge1", "type": "merge", "muted": False, "params": {}},
        {"id": "combustion1", "type": "combustion", "muted": False, "params": {"rate_factor": 12.0}},
        {"id": "flame_to_smoke1", "type": "flame_to_smoke", "muted": False, "params": {}},
        {"id": "buoyancy1", "type": "buoyancy", "muted": False, "params": {"gravity": [0.0, -9.81, 0.0]}},
        {"id": "ball1", "type": "sphere_body", "muted": False, "params": {"motion": "free", "center": [0.0, 1.0, 0.0]}},
        {"id": "solver1", "type": "solver", "muted": False,
         "params": {"max_vortons": 1024, "max_tracers": 32768, "grid_resolution": 24}},
        {"id": "flame_layer", "type": "render_layer", "muted": False,
         "params": {"species": "flame", "blend": "additive", "color_mode": "temperature_ramp"}},
        {"id": "smoke_layer", "type": "render_layer", "muted": False, "params": {"species": "smoke"}},
        {"id": "output1", "type": "output", "muted": False, "params": {}},
    ],
    "connections": [
        {"from": "emitter1", "from_port": "source", "to": "merge1", "to_port": "in"},
        {"from": "shape1", "from_port": "source", "to": "merge1", "to_port": "in"},
        {"from": "merge1", "from_port": "out", "to": "solver1", "to_port": "sources"},
        {"from": "combustion1", "from_port": "physics", "to": "solver1", "to_port": "physics"},
        {"from": "flame_to_smoke1", "from_port": "physics", "to": "solver1", "to_port": "physics"},
        {"from": "buoyancy1", "from_port": "physics", "to": "solver1", "to_port": "physics"},
        {"from": "ball1", "from_port": "body", "to": "solver1", "to_port": "bodies"},
        {"from": "solver1", "from_port": "simulation", "to": "output1", "to_port": "simulation"},
        {"from": "flame_layer", "from_port": "layer", "to": "output1", "to_port": "layers"},
        {"from": "smoke_layer", "from_port": "layer", "to": "output1", "to_port": "layers"},
    ],
    "editor": {"nodes": {"emitter1": {"x": 0.0, "y": 0.0, "collapsed": False}}},
}


def dump(doc):
    return json.dumps(doc, indent=2) + "\n"


def node(doc, node_id):
    for n in doc["nodes"]:
        if n["id"] == node_id:
            return n
    raise KeyError(node_id)


def index_of(doc, node_id):
    return [n["id"] for n in doc["nodes"]].index(node_id)


cases = []       # manifest entries, in order
files = {}       # file name -> bytes


def case(name, covers, expect, text=None, generate=None, open_finding=None, open_finding_cli=None):
    entry = {"file": name, "covers": covers, "expect": expect}
    if open_finding:
        entry["open_finding"] = open_finding
    if open_finding_cli:
        entry["open_finding_cli"] = open_finding_cli
    if generate is not None:
        entry["generate"] = generate
    else:
        files[name] = text if isinstance(text, bytes) else text.encode("utf-8")
    cases.append(entry)


def mutated(fn):
    doc = copy.deepcopy(BASE)
    fn(doc)
    return doc


base_text = dump(BASE)
E = index_of(BASE, "emitter1")
S = index_of(BASE, "solver1")

# ---- Syntax ------------------------------------------------------------------------------
cut = base_text.index('"vorton_rate"') + 5
case("truncated.json", "truncated JSON (cut inside a key of the first node's params)",
     [["/nodes/0/params"], ["not valid JSON"], ["missing closing quote", "end of input"]], base_text[:cut])
case("truncated-after-nodes.json", "truncated JSON (cut between two nodes)",
     [["/nodes"], ["not valid JSON"], ["end of input"]],
     base_text[:base_text.index('{\n      "id": "shape1"')])
case("trailing-garbage.json", "trailing garbage after the document",
     [["not valid JSON"], ["expected end of input"]], base_text + "}{\"more\": 1}\n")
case("trailing-comma.json", "a trailing comma in the nodes array",
     [["/nodes"], ["not valid JSON"]],
     base_text.replace('"params": {}\n    }\n  ],\n  "connections"', '"params": {}\n    },\n  ],\n  "connections"', 1))
case("single-quotes.json", "single-quoted strings",
     [["not valid JSON"]], base_text.replace('"format"', "'format'", 1))
case("nan-literal.json", "a bare NaN literal (not JSON)",
     [["/nodes/0/params/vorton_rate"], ["not valid JSON"]], base_text.replace("200.0", "NaN", 1))
case("infinity-literal.json", "a bare Infinity literal (not JSON)",
     [["/nodes/0/params/vorton_rate"], ["not valid JSON"]], base_text.replace("200.0", "Infinity", 1))
case("empty.json", "an empty file", [["empty document"]], "")
case("whitespace.json", "only whitespace", [["empty document"]], "  \n\t\n")
random.seed(6)
case("binary.bin", "a binary file (random bytes with NULs)", [["not valid JSON"]],
     bytes([0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A, 0x00]) + bytes(random.randrange(256) for _ in range(4096)))
case("invalid-utf8.json", "ill-formed UTF-8 inside a string",
     [["/name"], ["not valid JSON"], ["UTF-8"]],
     base_text.replace('"corpus-base"', '"corpus-\xff\xfe-base"', 1).encode("latin-1"))
case("duplicate-key.json", "a duplicate key in one object",
     [["/version", "version"], ["duplicate key"]],
     base_text.replace('"version": 2,', '"version": 2,\n  "version": 2,', 1))
case("deep-nesting-65.json", "arrays nested 65 deep inside a parameter (one past the limit)",
     [["/nodes/0/params/vorton_rate"], ["nested more than"]],
     base_text.replace("200.0", "[" * 65 + "]" * 65, 1))

# ---- Wrong document shape and types -------------------------------------------------------
case("array-root.json", "an array at the root", [["expected an object"], ["array"]], "[" + base_text + "]")
case("null-root.json", "null at the root", [["expected an object"], ["null"]], "null\n")
case("number-root.json", "a number at the root", [["expected an object"], ["integer", "number"]], "42\n")
case("wrong-type-nodes.json", "nodes is an object instead of an array",
     [["/nodes"], ["expected an array"]], dump(mutated(lambda d: d.__setitem__("nodes", {"emitter1": {}}))))
case("wrong-type-node.json", "a node is a string",
     [["/nodes/1"], ["expected an object"]],
     dump(mutated(lambda d: d["nodes"].__setitem__(1, "shape1"))))
case("wrong-type-id.json", "a node id is a number",
     [["/nodes/0/id"], ["expected a string"]], dump(mutated(lambda d: d["nodes"][0].__setitem__("id", 7))))
case("wrong-type-param.json", "a float parameter holds a string",
     [["/nodes/0/params/vorton_rate"], ["expected a number"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("vorton_rate", "fast"))))
case("wrong-type-int.json", "an integer parameter holds a fraction",
     [[f"/nodes/{S}/params/max_vortons"], ["expected an integer"]],
     dump(mutated(lambda d: node(d, "solver1")["params"].__setitem__("max_vortons", 1024.5))))
case("wrong-type-bool.json", "muted is a string",
     [["/nodes/0/muted"], ["expected true or false"]],
     dump(mutated(lambda d: d["nodes"][E].__setitem__("muted", "yes"))))
case("wrong-type-vec3.json", "a vector parameter has two components",
     [["/nodes/0/params/velocity"], ["array of 3 numbers"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("velocity", [0.0, 1.0]))))
case("wrong-type-vec3-component.json", "a vector component is null",
     [["/nodes/0/params/size/1"], ["expected a number"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("size", [0.3, None, 0.3]))))
case("wrong-type-enum.json", "an enum parameter holds a number",
     [["/nodes/0/params/shape"], ["expected a string"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("shape", 2))))
case("wrong-type-connections.json", "connections is a string",
     [["/connections"], ["expected an array"]], dump(mutated(lambda d: d.__setitem__("connections", "all"))))
case("wrong-type-version.json", "the version is a string",
     [["/version"], ["expected an integer"]], dump(mutated(lambda d: d.__setitem__("version", "2"))))
case("missing-nodes.json", "no nodes key", [["nodes"], ["missing key"]],
     dump(mutated(lambda d: d.pop("nodes"))))
case("missing-node-type.json", "a node without a type", [["/nodes/1"], ["missing key 'type'"]],
     dump(mutated(lambda d: d["nodes"][1].pop("type"))))
case("empty-node-id.json", "an empty node id", [["/nodes/1/id"], ["cannot be empty"]],
     dump(mutated(lambda d: d["nodes"][1].__setitem__("id", ""))))

# ---- Unknown things -----------------------------------------------------------------------
case("unknown-node-type.json", "an unknown node type",
     [["/nodes/1/type"], ["unknown node type 'flamethrower'"]],
     dump(mutated(lambda d: d["nodes"][1].__setitem__("type", "flamethrower"))))
case("unknown-parameter.json", "an unknown parameter (a typo)",
     [["/nodes/0/params/temprature"], ["unknown param 'temprature'"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("temprature", 900.0))))
case("unknown-port.json", "a connection from an unknown port",
     [["/connections/3/from_port"], ["unknown port 'heat_out'"]],
     dump(mutated(lambda d: d["connections"][3].__setitem__("from_port", "heat_out"))))
case("unknown-input-port.json", "a connection into an unknown port",
     [["/connections/6/to_port"], ["unknown port 'spheres'"]],
     dump(mutated(lambda d: d["connections"][6].__setitem__("to_port", "spheres"))))
case("unknown-enum-option.json", "an unknown enum option",
     [["/nodes/0/params/shape"], ["unknown option 'pyramid'"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("shape", "pyramid"))))
case("unknown-top-level-key.json", "an unknown top-level key",
     [["/solvr"], ["unknown key 'solvr'"]], dump(mutated(lambda d: d.__setitem__("solvr", {}))))
case("unknown-node-key.json", "an unknown key in a node",
     [["/nodes/1/colour"], ["unknown key 'colour'"]],
     dump(mutated(lambda d: d["nodes"][1].__setitem__("colour", "red"))))
case("unknown-editor-node.json", "editor metadata for a node that does not exist",
     [["/editor/nodes/ghost"], ["unknown node 'ghost'"]],
     dump(mutated(lambda d: d["editor"]["nodes"].__setitem__("ghost", {"x": 1.0, "y": 2.0}))))

# ---- Graph structure ----------------------------------------------------------------------
case("dangling-connection.json", "a connection to a node that does not exist",
     [["/connections/2/to"], ["dangling connection"], ["solver9"]],
     dump(mutated(lambda d: d["connections"][2].__setitem__("to", "solver9"))))
case("dangling-source.json", "a connection from a node that does not exist",
     [["/connections/0/from"], ["dangling connection"], ["emitter7"]],
     dump(mutated(lambda d: d["connections"][0].__setitem__("from", "emitter7"))))
case("duplicate-connection.json", "the same wire twice",
     [["merge1"], ["duplicate connection"]],
     dump(mutated(lambda d: d["connections"].append(dict(d["connections"][0])))))
case("self-connection.json", "a node wired to itself",
     [["merge1"], ["self connection"]],
     dump(mutated(lambda d: d["connections"].append(
         {"from": "merge1", "from_port": "out", "to": "merge1", "to_port": "in"}))))


def add_cycle(d):
    d["nodes"].append({"id": "merge2", "type": "merge", "muted": False, "params": {}})
    d["connections"].append({"from": "merge1", "from_port": "out", "to": "merge2", "to_port": "in"})
    d["connections"].append({"from": "merge2", "from_port": "out", "to": "merge1", "to_port": "in"})


case("cycle.json", "a cycle through two Merge nodes", [["merge1", "merge2"], ["cycle"]], dump(mutated(add_cycle)))
case("type-mismatch.json", "a Source output wired into the output's Layer input",
     [["output1"], ["type mismatch"]],
     dump(mutated(lambda d: d["connections"].append(
         {"from": "emitter1", "from_port": "source", "to": "output1", "to_port": "layers"}))))
case("input-to-input.json", "a wire starting at an input port",
     [["solver1"], ["input-to-input"]],
     dump(mutated(lambda d: d["connections"].append(
         {"from": "solver1", "from_port": "physics", "to": "output1", "to_port": "simulation"}))))
case("duplicate-node-id.json", "two nodes with the same id",
     [["/nodes/2/id"], ["duplicate node id 'emitter1'"]],
     dump(mutated(lambda d: d["nodes"][2].__setitem__("id", "emitter1"))))


def two_solvers(d):
    d["nodes"].append({"id": "solver2", "type": "solver", "muted": False, "params": {}})


case("two-solvers.json", "two Solver nodes", [["solver2"], ["two Solver nodes"]], dump(mutated(two_solvers)))


def no_solver(d):
    d["nodes"] = [n for n in d["nodes"] if n["id"] != "solver1"]
    d["connections"] = [c for c in d["connections"] if "solver1" not in (c["from"], c["to"])]


case("missing-solver.json", "no Solver node", [["no solver"]], dump(mutated(no_solver)))


def no_emitter(d):
    gone = {"emitter1", "shape1"}
    d["nodes"] = [n for n in d["nodes"] if n["id"] not in gone]
    d["connections"] = [c for c in d["connections"] if c["from"] not in gone and c["to"] not in gone]
    d["editor"]["nodes"] = {}


case("missing-emitter.json", "no emitter or initial shape", [["merge1", "solver1"], ["no emitter"]],
     dump(mutated(no_emitter)))


def unwired_solver(d):
    d["connections"] = [c for c in d["connections"] if c["to"] != "solver1" or c["to_port"] != "sources"]


case("solver-without-sources.json", "the solver's required Sources input is unconnected",
     [["solver1"], ["missing required input"]], dump(mutated(unwired_solver)))


def muted_solver(d):
    node(d, "solver1")["muted"] = True


case("muted-solver.json", "the solver is muted", [["solver1"], ["cannot be muted"]], dump(mutated(muted_solver)))

# ---- Numbers -------------------------------------------------------------------------------
case("nan-string.json", "NaN spelt as a string (JSON has no NaN)",
     [["/nodes/0/params/vorton_rate"], ["expected a number, found a string"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("vorton_rate", "NaN"))))
case("inf-string.json", "Infinity spelt as a string",
     [["/nodes/0/params/temperature"], ["expected a number, found a string"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("temperature", "Infinity"))))
case("inf-overflow.json", "1e999 overflows a double to Inf",
     [["/nodes/0/params/temperature"], ["number overflow", "not finite"]], base_text.replace("900.0", "1e999", 1))
case("neg-inf-overflow.json", "-1e999 in a vector component",
     [["/nodes/5/params/gravity/1"], ["number overflow", "not finite"]], base_text.replace("-9.81", "-1e999", 1))
case("huge-number.json", "1e300: finite but far outside the declared range",
     [["emitter1"], ["vorton_rate"], ["outside the allowed range"]], base_text.replace("200.0", "1e300", 1))
case("float-overflow.json", "1e39: a double but above float's range",
     [["emitter1"], ["vorton_rate"], ["outside the allowed range", "not finite"]],
     base_text.replace("200.0", "1e39", 1))
case("vec3-beyond-float.json",
     "a velocity component beyond a 32-bit float (it would load as infinity and save as null)",
     [["/nodes/0/params/velocity/0"], ["out of range for a 32-bit float"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].__setitem__("velocity", [1e300, 0.8, 0.0]))))
case("huge-integer.json", "an integer too large for 64 bits (parses as a double)",
     [[f"/nodes/{S}/params/max_vortons"], ["expected an integer"]],
     base_text.replace('"max_vortons": 1024', '"max_vortons": 123456789012345678901234567890', 1))
case("huge-unsigned.json", "an unsigned integer above the signed 64-bit range",
     [[f"/nodes/{S}/params/seed"], ["integer too large"]],
     dump(mutated(lambda d: node(d, "solver1")["params"].__setitem__("seed", 18446744073709551615))))
case("negative-number.json", "a negative absolute temperature",
     [["emitter1"], ["temperature"], ["outside the allowed range"]], base_text.replace("900.0", "-50.0", 1))
case("negative-count.json", "a negative vorton cap",
     [["solver1"], ["max_vortons"], ["outside the allowed range"]],
     dump(mutated(lambda d: node(d, "solver1")["params"].__setitem__("max_vortons", -100))))
case("negative-shape-count.json", "a negative particle count on an initial shape",
     [["shape1"], ["vortons"], ["outside the allowed range"]],
     dump(mutated(lambda d: node(d, "shape1")["params"].__setitem__("vortons", -1))))
case("negative-zero-time-step.json", "a zero time step",
     [["solver1"], ["time_step"], ["outside the allowed range"]],
     dump(mutated(lambda d: node(d, "solver1")["params"].__setitem__("time_step", -0.0))))
case("fractions-over-one.json", "fuel + flame + smoke above 1",
     [["emitter1"], ["more than 1"]],
     dump(mutated(lambda d: d["nodes"][E]["params"].update({"fuel": 0.7, "flame": 0.5}))))
case("substeps-over-max.json", "more substeps than the maximum",
     [["solver1"], ["max_substeps", "substeps"], ["below"]],
     dump(mutated(lambda d: node(d, "solver1")["params"].update({"substeps": 16, "max_substeps": 4}))))
case("denormal.json", "a denormal time step, far below the minimum",
     [["solver1"], ["time_step"], ["outside the allowed range"]],
     dump(mutated(lambda d: node(d, "solver1")["params"].__setitem__("time_step", 5e-324))))

def with_physics(node_id, node_type, params):
    def fn(d):
        d["nodes"].append({"id": node_id, "type": node_type, "muted": False, "params": params})
        d["connections"].append({"from": node_id, "from_port": "physics", "to": "solver1", "to_port": "physics"})
    return fn


case("vortex-zero-axis.json", "a Vortex force with a zero axis",
     [["whirl1"], ["axis"], ["too short to give a direction"]],
     dump(mutated(with_physics("whirl1", "vortex", {"axis": [0.0, 0.0, 0.0]}))))
case("turbulence-zero-scale.json", "a Turbulence force of zero wavelength",
     [["stir1"], ["scale"], ["outside the allowed range"]],
     dump(mutated(with_physics("stir1", "turbulence", {"scale": 0.0}))))

# ---- Versions ------------------------------------------------------------------------------
case("future-version.json", "a format version from the future",
     [["/version"], ["from the future"]], dump(mutated(lambda d: d.__setitem__("version", 99))))
case("version-zero.json", "version 0 (does not exist)",
     [["/version"], ["does not exist"]], dump(mutated(lambda d: d.__setitem__("version", 0))))
case("wrong-format.json", "another program's JSON",
     [["/format"], ["not a Pyrograph preset"]], dump(mutated(lambda d: d.__setitem__("format", "blender-nodes"))))
case("missing-format.json", "no format key", [["format"], ["missing key"]], dump(mutated(lambda d: d.pop("format"))))
case("runtime-export-as-preset.json",
     "a broken runtime export where a preset is expected (the CLI's validate reads exports too)",
     [["/format", "/simulation"], ["not a Pyrograph preset", "missing key"]],
     dump({"format": "pyrograph-runtime", "version": 1, "simulation": {}}))
V1 = {"format": "pyrograph-preset", "version": 1, "name": "old",
      "nodes": [{"id": "emitter1", "kind": "emitter", "settings": {"rate": 50.0}, "pos": [0, 0]}],
      "links": [["emitter1", "source", "solver1"]]}
case("v1-bad-link.json", "a version-1 preset whose link has three parts",
     [["/links/0"], ["expected [fromNode, fromPort, toNode, toPort]"]], dump(V1))
V1b = copy.deepcopy(V1)
V1b["links"] = []
V1b["nodes"][0]["settings"]["center"] = {"x": 1.0, "y": 2.0}
case("v1-bad-vector.json", "a version-1 vector with two components",
     [["/nodes/0/settings/center"], ["version 1"]], dump(V1b))

# ---- Big inputs, generated at test time ------------------------------------------------------
HEAD = '{"format": "pyrograph-preset", "version": 2, "name": "big", "nodes": ['
case("huge-60mb.json", "a 60 MB file (1.7 million Merge nodes)", [["too large"]],
     generate={
    "kind": "template", "parts": [
        {"text": HEAD},
        {"unit": '{"id": "m{n}", "type": "merge"}', "separator": ",", "count": 1700000},
        {"text": '], "connections": []}'}]})
case("nested-root-100000.json", "arrays nested 100,000 deep at the root",
     [["/0/0/0/0"], ["nested more than"]],
     generate={"kind": "template", "parts": [{"nested": 100000}]})
case("nested-param-100000.json", "arrays nested 100,000 deep inside a parameter",
     [["/nodes/0/params/vorton_rate/0/0"], ["nested more than"]],
     generate={"kind": "template", "parts": [
         {"text": HEAD + '{"id": "emitter1", "type": "emitter", "params": {"vorton_rate": '},
         {"nested": 100000},
         {"text": '}}]}'}]})
case("many-nodes-chain.json",
     "100,000 Merge nodes in one chain (10 MB: under the size limit, a test of quadratic work)",
     [["too many", "limit", "cycle"]],
     generate={
         "kind": "template", "parts": [
             {"text": HEAD},
             {"unit": '{"id": "m{n}", "type": "merge"}', "separator": ",", "count": 100000},
             {"text": '], "connections": ['},
             {"unit": '{"from": "m{n}", "from_port": "out", "to": "m{n+1}", "to_port": "in"}', "separator": ",",
              "count": 99999},
             {"text": ', {"from": "m99999", "from_port": "out", "to": "m0", "to_port": "in"}]}'}]})
case("a-directory.json", "a directory where a file is expected", [["is a directory"]],
     generate={"kind": "directory"})
case("missing-file.json", "a file that does not exist", [["no such file"]], generate={"kind": "missing"})

# ---- Runtime exports: damaged in one place each --------------------------------------------
# A minimal valid runtime export is written by the nodes library, not here; these files only
# need to be wrong in a way the loader must name.
runtime_cases = []


def rcase(name, covers, expect, text):
    runtime_cases.append({"file": name, "covers": covers, "expect": expect})
    files[os.path.join("runtime", name)] = text.encode("utf-8")


rcase("preset-as-runtime.json", "a preset opened as a runtime export",
      [["/format"], ["not a Pyrograph runtime export"]], base_text)
rcase("future-version.json", "a runtime version from the future",
      [["/version"], ["not supported"]], json.dumps({"format": "pyrograph-runtime", "version": 7}))
rcase("missing-simulation.json", "no simulation object",
      [["missing key 'simulation'"]], json.dumps({"format": "pyrograph-runtime", "version": 1}))
rcase("truncated.json", "truncated runtime JSON", [["not valid JSON"]],
      '{"format": "pyrograph-runtime", "version": 1, "simulation": {"name": "x", "solver": {"theta": 0.')
rcase("array-root.json", "an array at the root", [["expected a JSON object"]], "[1, 2, 3]")
rcase("nested.json", "deep nesting", [["nested more than"]],
      '{"format": "pyrograph-runtime", "version": 1, "simulation": ' + "[" * 5000 + "]" * 5000 + "}")
rcase("empty.json", "an empty runtime file", [["empty document"]], "")

manifest = {
    "comment": "Written by make_corpus.py: edit that, not this. Each case: the file, what it covers, and the "
               "parts its refusal message must contain (case-insensitive; a list means any of them). The test "
               "also requires the file name. 'generate' cases are written into the build directory at test time.",
    "cases": cases,
    "runtime_cases": runtime_cases,
}

os.makedirs(RUNTIME, exist_ok=True)
for name in os.listdir(HERE):
    p = os.path.join(HERE, name)
    if os.path.isfile(p) and name not in ("make_corpus.py", "README.md"):
        os.remove(p)
for name in os.listdir(RUNTIME):
    os.remove(os.path.join(RUNTIME, name))
for name, data in files.items():
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
with open(os.path.join(HERE, "manifest.json"), "w") as f:
    f.write(json.dumps(manifest, indent=2) + "\n")
print(f"{len(cases)} preset cases ({sum(1 for c in cases if 'generate' in c)} generated), "
      f"{len(runtime_cases)} runtime cases")
