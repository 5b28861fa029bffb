#!/usr/bin/env python3
"""node_reference: docs/nodes.md, the ROS nodes' topics, services and parameters, from the code.

  scripts/node_reference.py                 # print the page
  scripts/node_reference.py --write FILE [README]  # write it (docs/nodes.md; README's summary)
  scripts/node_reference.py --check FILE [README]  # exit 1, naming the first difference
  (--root DIR first: read another tree than this one)

Where each column comes from (nothing is typed here but the rules that read it):
- parameters: the calls that read them in the node's source (checked_param, param, param<T>,
  read_name_list_param, getParam and the list readers), so a parameter the code reads cannot be
  missing; prospec_agent's also from its registry (src/ros/agent_node_params.cpp), whose
  one-line descriptions are used, and a parameter read but not in the registry is an error;
- type: the reading call's template type, its fallback literal, or the declared type of the
  field it is read into (the options structs in the node's headers);
- code default: the fallback in the reading call (a literal, or the field's initialiser);
- launch default: what the node's launch file gives it (config/agent.yaml for prospec_agent,
  launch/sim.launch's arguments for mujoco_sim; observation_assembler takes a robot's own file);
- range: checked_param's lower bound (the node refuses a value below it); cfg/Agent.cfg's
  minimum and maximum for the live settings;
- unit: from the name (*_env_steps, *_every_updates, ...) or a description that says s;
- topics and services: the advertise, subscribe and advertiseService calls, their types from
  the template argument or the callback's signature, descriptions from the node header's comment.
"""
import os
import re
import sys
import xml.etree.ElementTree as ET

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

NODES = [
    {"name": "prospec_agent", "class": "AgentNode",
     "sources": ["src/ros/agent_node_options.cpp", "src/ros/agent_node.cpp"],
     "header": "include/prospec/ros/agent_node.h",
     "structs": [("include/prospec/ros/agent_node.h", "AgentNodeOptions"),
                 ("include/prospec/agent/agent_runtime.h", "RuntimeOptions"),
                 ("include/prospec/ros/agent_conversions.h", "MarkerStyle"),
                 ("include/prospec/agent/agent_health.h", "HealthThresholds")],
     "registry": "src/ros/agent_node_params.cpp",
     "yaml": "config/agent.yaml", "launch": "launch/agent.launch",
     "reconfigure": "cfg/Agent.cfg",
     "main": ["mode", "resume", "run_dir", "max_planner_candidates", "health_warn_silence"]},
    {"name": "mujoco_sim", "class": "MujocoSimNode",
     "sources": ["src/ros/sim_node.cpp"], "header": "include/prospec/ros/sim_node.h",
     "structs": [("include/prospec/ros/sim_node.h", "SimNodeOptions"),
                 ("include/prospec/sim/environment.h", "EnvironmentOptions")],
     "launch": "launch/sim.launch",
     "main": ["task", "lock_step", "real_time_factor", "render_backend", "republish_after"]},
    {"name": "observation_assembler", "class": "ObservationAssemblerNode",
     "sources": ["src/ros/observation_assembler_node.cpp"],
     "header": "include/prospec/ros/observation_assembler_node.h",
     "structs": [("include/prospec/ros/observation_assembler_node.h", "AssemblerNodeOptions"),
                 ("include/prospec/agent/observation_assembler.h", "AssemblerOptions"),
                 ("include/prospec/core/task_description.h", "TaskDescription")],
     "yaml": "config/robot/cartpole_mujoco.yaml", "yaml_is_example": True,
     "main": ["image_topic", "state_topic", "control_timestep", "sample_period", "input_timeout"]},
]
LAUNCH_ARGS = "launch/train.launch"


class ReferenceError(Exception):
    pass


def read(path):
    with open(os.path.join(ROOT, path)) as f:
        return f.read()


def strip_comments(code):
    code = re.sub(r"/\*.*?\*/", "", code, flags=re.S)
    return re.sub(r"//[^\n]*", "", code)


CPP_TYPES = {"bool": "bool", "int": "int", "int64_t": "int", "uint64_t": "int", "size_t": "int",
             "double": "double", "float": "double", "std::string": "string",
             "std::vector<std::string>": "list of strings",
             "std::vector<double>": "list of numbers"}


def struct_fields(path, name):
    """{field: (type, initialiser or None, comment)} of `struct name` in header `path`."""
    text = read(path)
    m = re.search(r"struct " + name + r" \{\n(.*?)\n\};", text, re.S)
    if not m:
        raise ReferenceError(f"{path}: no struct {name}")
    fields, above = {}, []
    for line in m.group(1).splitlines():
        if line.strip().startswith("//"):
            above.append(line.strip()[2:].strip())
            continue
        comment = line.split("//", 1)[1].strip() if "//" in line else ""
        if not comment or re.fullmatch(r"s( \(\w+( time)?\))?", comment):
            # A bare unit ("s (wall)") says nothing more: the lines above say what it is.
            comment = " ".join(above + ([comment] if comment else []))
        above = []
        decl = line.split("//", 1)[0].strip()
        d = re.match(r"([\w:<>]+)\s+(.+);$", decl)
        if not d or d.group(1) not in CPP_TYPES:
            continue
        for part in d.group(2).split(","):
            p = re.match(r"\s*(\w+)\s*(?:=\s*(.+?))?\s*$", part)
            if p:
                fields[p.group(1)] = (CPP_TYPES[d.group(1)], p.group(2), comment)
    return fields


def literal(expr):
    """A C++ literal as the page writes it, or None when `expr` is not one."""
    expr = expr.strip()
    if re.fullmatch(r"-?\d+", expr):
        return expr, "int"
    if re.fullmatch(r"-?\d*\.\d*(e-?\d+)?|-?\d+e-?\d+", expr):
        return expr, "double"
    if expr in ("true", "false"):
        return expr, "bool"
    if re.fullmatch(r'"[^"]*"', expr):
        return expr, "string"
    return None


def resolve(expr, fields):
    """(default text, type) of a fallback expression: a literal or a field's initialiser."""
    lit = literal(expr)
    if lit:
        return lit
    field = expr.strip().split(".")[-1]
    if re.fullmatch(r"\w+", field) and field in fields:
        ftype, init, _ = fields[field]
        if init is not None:
            lit = literal(init)
            return (lit[0] if lit else f"`{init}`"), ftype
        return ("empty" if ftype in ("string", "list of strings") else "-"), ftype
    return f"`{expr.strip()}`", None


def parameter_reads(node, fields):
    """{name: {type, code_default, min}} of every parameter the node's sources read."""
    reads = {}
    for src in node["sources"]:
        code = strip_comments(read(src))
        local = dict(re.findall(r'std::string (\w+) = ("[^"]*");', code))
        fields = dict(fields, **{k: ("string", v, "") for k, v in local.items()})
        for m in re.finditer(r'checked_param\(\s*\w+,\s*"([^"]+)",\s*([^,]+),\s*([^)]+)\)', code):
            default, ptype = resolve(m.group(2), fields)
            minimum = m.group(3).strip()
            reads[m.group(1)] = {"type": ptype or (literal(minimum) or ("", None))[1],
                                 "code_default": default, "min": minimum}
        for m in re.finditer(r'\.param<([\w:]+)>\(\s*"([^"]+)",\s*([^,]+),\s*([^;]+?)\);', code):
            default, _ = resolve(m.group(4), fields)
            reads[m.group(2)] = {"type": CPP_TYPES.get(m.group(1), m.group(1)),
                                 "code_default": default}
        for m in re.finditer(r'\.param\(\s*"([^"]+)",\s*([\w.]+),\s*([^;]+?)\);', code):
            default, ptype = resolve(m.group(3), fields)
            reads[m.group(1)] = {"type": ptype, "code_default": default}
        for m in re.finditer(r'read_name_list_param\(\s*\w+,\s*"([^"]+)"', code):
            reads[m.group(1)] = {"type": "node names (list or text)", "code_default": "see text"}
        for m in re.finditer(r'string_list\(\s*\w+,\s*"([^"]+)"\)', code):
            reads[m.group(1)] = {"type": "list of strings", "code_default": "empty"}
        for m in re.finditer(r'bound_list\(\s*\w+,\s*"([^"]+)",\s*[^,]+,\s*([^)]+)\)', code):
            reads[m.group(1)] = {"type": "number or list of numbers",
                                 "code_default": m.group(2).strip() + " each"}
        for m in re.finditer(r'getParam\("([^"]+)",\s*(\w+)\)', code):
            reads.setdefault(m.group(1), {"type": "list of strings", "code_default": "empty"})
        for m in re.finditer(r'\{"(\w+)", "([\w.]+)"\},', code):  # the launch conveniences
            reads[m.group(1)] = {"type": "config value", "code_default": "the config's",
                                 "key": m.group(2)}
    return reads


def registry(path):
    """[(name, what, setting)] of agent_node_params.cpp's table, in its order."""
    out = []
    for m in re.finditer(r'\{"(\w+)",\s*"((?:[^"\\]|\\.)*)"(,\s*false)?\}', read(path)):
        out.append((m.group(1), m.group(2), m.group(3) is None))
    if not out:
        raise ReferenceError(f"{path}: no parameter table found")
    return out


def yaml_comments(path):
    """{key: its trailing comment, continuation lines joined} of a flat YAML file."""
    comments, last = {}, None
    for line in read(path).splitlines():
        m = re.match(r"(\w+):[^#]*(?:#\s*(.*))?$", line)
        if m:
            last = m.group(1)
            comments[last] = (m.group(2) or "").strip()
        elif last and re.match(r"\s{10,}#\s*(.*)", line) and comments.get(last):
            comments[last] += " " + re.match(r"\s+#\s*(.*)", line).group(1).strip()
        else:
            last = None
    return comments


def launch_params(path):
    """{param: value} a launch file sets on its node, $(arg x) resolved to x's default."""
    root = ET.fromstring(read(path))
    args = {a.get("name"): a.get("default", a.get("value", "")) for a in root.iter("arg")}

    def subst(v):
        return re.sub(r"\$\(arg (\w+)\)", lambda m: args.get(m.group(1), ""), v or "")
    out = {}
    for node in root.iter("node"):
        for p in node.iter("param"):
            out[p.get("name")] = subst(p.get("value"))
        for p in node.iter("rosparam"):
            if p.get("param"):
                out[p.get("param")] = subst((p.text or "").strip())
    return out


def launch_comment_descriptions(path):
    """{name: text} from the header comment's "name  text" lines (continuations joined)."""
    m = re.search(r"<!--(.*?)-->", read(path), re.S)
    out, last = {}, None
    for line in (m.group(1) if m else "").splitlines():
        d = re.match(r"\s{7}(\w+(?:/\w+)?(?:, \w+)*)(?:\s{2,}| (?=\())(\S.*)$", line)
        if d:
            last = []
            for n in d.group(1).split(","):
                first, _, second = n.strip().partition("/")  # image_width/height
                last.append(first)
                if second:
                    last.append(first.rsplit("_", 1)[0] + "_" + second)
            # "image_width/height, camera (MJCF camera id)": the text is the last name's.
            for n in last:
                out[n] = ""
            out[last[-1]] = d.group(2).strip()
            last = last[-1:]
        elif last and re.match(r"\s{15,}\S", line):
            for n in last:
                out[n] += " " + line.strip()
        else:
            last = None
    return out


def header_mentions(path):
    """The node header's leading comment as clauses, for a parameter it names as ~name."""
    lines = []
    for line in read(path).splitlines():
        if not line.startswith("//"):
            break
        lines.append(line[2:].strip())
    clauses = [c.strip() for c in re.split(r"(?<=[.;])\s+", " ".join(lines))]
    # Short prose only: a clause that runs over an indented list is not a description.
    return [c for c in clauses if c and len(c) <= 200 and "  " not in c]


def mentioned(clauses, name):
    for c in clauses:
        if re.search(r"~" + name + r"\b", c):
            return c
    return ""


def unit(name, ptype, what):
    if name.endswith("_env_steps"):
        return "env steps"
    if name.endswith("_every_updates"):
        return "updates"
    if name.endswith("episode_steps"):
        return "agent steps"
    if name.endswith("_episodes"):
        return "episodes"
    if name in ("image_width", "image_height"):
        return "px"
    if name.endswith("marker_width"):
        return "m"
    if name == "real_time_factor":
        return "x real time"
    if ptype in ("double", "int") and re.search(r"(?:^|[\s(])(s|seconds)(?:[\s,)]|$)", what or ""):
        return "s"
    return "-"


def cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def yaml_text(value):
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    if value == "":
        return '""'
    if isinstance(value, list):
        return "[" + ", ".join(str(v) for v in value) + "]"
    return str(value)


def parameters_table(node):
    fields = {}
    for path, struct in node["structs"]:
        fields.update(struct_fields(path, struct))
    reads = parameter_reads(node, fields)
    described = {}
    if node.get("launch") and node["name"] == "mujoco_sim":
        described = launch_comment_descriptions(node["launch"])
    comments = yaml_comments(node["yaml"]) if node.get("yaml") else {}
    values = {}
    if node.get("yaml"):
        values = yaml.safe_load(read(node["yaml"])) or {}
    launch = launch_params(node["launch"]) if node.get("launch") else {}
    clauses = header_mentions(node["header"])
    entries = header_descriptions(node)
    rows = []
    if node.get("registry"):
        listed = registry(node["registry"])
        names = [n for n, _, setting in listed if setting]
        unlisted = sorted(set(reads) - {n for n, _, _ in listed})
        if unlisted:
            raise ReferenceError(f"{node['name']}: read by the code but not in "
                                 f"{node['registry']}: {', '.join(unlisted)}")
        whats = {n: w for n, w, _ in listed}
    else:
        names = list(reads)
        whats = {}
    for name in names:
        r = reads.get(name, {"type": None, "code_default": "-"})
        what = whats.get(name) or described.get(name) or comments.get(name) or ""
        if not what and name in fields:
            what = fields[name][2]
        if not what or what in ("s", "s (wall)"):
            what = entries.get(name) or mentioned(clauses, name) or what
        if r.get("key"):
            what += f" (sets `{r['key']}`)" if r["key"] not in what else ""
        # The launch file loads its YAML first and sets its own params after, which win.
        if name in launch:
            given = launch[name] if launch[name] != "" else '""'
            source = node["launch"]
        elif node.get("yaml") and not node.get("yaml_is_example") and name in values:
            given = yaml_text(values[name])
            source = node["yaml"]
        else:
            given, source = "-", ""
        given = re.sub(r"\$\(find prospec\)", "<pkg>", given)
        rng = f">= {r['min']}" if r.get("min") else "-"
        ptype = r["type"] or "-"
        rows.append(f"| `{name}` | {ptype} | {cell(given)} | {cell(r['code_default'])} | "
                    f"{rng} | {unit(name, ptype, what)} | {cell(what)} |")
    head = [f"| parameter | type | launch default | code default | range | unit | what |",
            "|---|---|---|---|---|---|---|"]
    # Parameters the node writes (setParam) or, in the registry, marks as not settings.
    written = {}
    for src in node["sources"]:
        for m in re.finditer(r'(\w+)\.setParam\(\s*"(\w+)"', strip_comments(read(src))):
            written.setdefault(m.group(2), "private" if "private" in m.group(1) else "global")
    if node.get("registry"):
        for n, w, setting in registry(node["registry"]):
            if not setting:
                written[n] = w
    if written:
        rows += ["", "Written by the node or a library it uses, not settings:", "",
                 "| parameter | what |", "|---|---|"]
        for n, w in written.items():
            shown = f"`~{n}`" if w != "global" else f"`{n}`"
            what = w if w not in ("private", "global") else {
                "robot_description": "the task's URDF (urdfdom-checked), for robot_state_publisher "
                                     "and rviz"}.get(n, "")
            rows.append(f"| {shown} | {cell(what)} |")
    sources = ", ".join(f"`{s}`" for s in node["sources"])
    given_from = (f"`{node['launch']}`, over the `{node['yaml']}` it loads first"
                  if node.get("yaml") and not node.get("yaml_is_example")
                  else "`" + node["launch"] + "`" if node.get("launch") else "none (the robot's own file)")
    note = (f"Read in {sources}; launch default: {given_from}"
            + (f"; the list and its descriptions: `{node['registry']}`" if node.get("registry") else "")
            + ". A `-` default: the node takes none from its launch file.")
    return [note, ""] + head + rows, set(names)


def header_descriptions(node):
    """{topic or service name: text} from the node header's leading comment: an entry is
    "//   name  text" and the deeper-indented lines under it."""
    out, last, indent = {}, None, 0
    for line in read(node["header"]).splitlines():
        if not line.startswith("//"):
            break
        m = re.match(r"//(\s{2,})(~?/?[\w/]+)\s{2,}(\S.*)$", line)
        if m:
            last, indent = m.group(2).lstrip("~"), len(m.group(1))
            out[last] = m.group(3).strip()
        elif last and re.match(r"//\s{%d,}\S" % (indent + 2), line):
            out[last] += " " + line[2:].strip()
        else:
            last = None
    return out


def srv_request(stype):
    """The request fields of a service type, as `{a, b}`."""
    known = {"std_srvs/SetBool": "{data}", "std_srvs/Trigger": "{}"}
    if stype in known:
        return known[stype]
    path = os.path.join("srv", stype.split("/")[-1] + ".srv")
    if not stype.startswith("prospec/") or not os.path.exists(os.path.join(ROOT, path)):
        return "-"
    request = read(path).split("---")[0]
    names = [line.split()[1] for line in request.splitlines()
             if line.strip() and not line.lstrip().startswith("#")]
    return "{" + ", ".join(names) + "}"


def topics_and_services(node):
    code = "\n".join(strip_comments(read(s)) for s in node["sources"])
    header = strip_comments(read(node["header"]))
    text = header_descriptions(node)
    found = []
    for m in re.finditer(r'(\w+)\.advertise<([\w:]+)>\(\s*[^";]*?"([^"]+)"', code):
        found.append((m.group(3), m.group(1), "published", m.group(2).replace("::", "/")))
    for m in re.finditer(r'ImageTransport\((\w+)\)\.advertise\(\s*"([^"]+)"', code):
        found.append((m.group(2), m.group(1), "published", "sensor_msgs/Image (image_transport)"))
    def callback_type(callback):
        # void Node::cb(const T::ConstPtr&), const TConstPtr& or const ros::MessageEvent<T const>&
        sig = re.search(r"void \w+::" + callback + r"\(const (?:ros::MessageEvent<)?([\w:]+?)"
                        r"(?:::ConstPtr|ConstPtr| const>)", code)
        return sig.group(1).replace("::", "/") if sig else "-"
    for m in re.finditer(r'(\w+)\.subscribe\(\s*"([^"]+)",\s*\d+,\s*&\w+::(\w+)', code):
        found.append((m.group(2), m.group(1), "subscribed", callback_type(m.group(3))))
    for m in re.finditer(r'(\w+)\.subscribe\(\s*o\.(\w+),\s*\d+,\s*&\w+::(\w+)', code):
        found.append((m.group(2), "param", "subscribed", callback_type(m.group(3))))
    for m in re.finditer(r'(\w+)\.advertise<([\w:]+)>\(\s*o\.(\w+)', code):
        found.append((m.group(3), "param", "published", m.group(2).replace("::", "/")))
    for name, desc in text.items():  # subscriptions made through a helper (the agent's streams)
        if "(subscribed" in desc and not any(t[0] == name for t in found):
            found.append((name, "nh", "subscribed", desc.split()[0]))
    if "on_diagnostics" in code:
        found.append(("/diagnostics", "nh", "published", "diagnostic_msgs/DiagnosticArray"))
    if "TransformBroadcaster" in header:
        found.append(("/tf", "nh", "published", "tf2_msgs/TFMessage"))
    rows, seen = ["| topic | direction | type | what |", "|---|---|---|---|"], set()
    for name, handle, direction, mtype in found:
        if (name, direction) in seen:
            continue
        seen.add((name, direction))
        if handle == "param":
            shown = f"the topic `~{name}` names"
        elif name.startswith("/") or not handle.startswith("private"):
            shown = f"`{name}`"
        else:
            shown = f"`~{name}`"
        desc = text.get(name, "")
        if mtype == "-" and desc:
            mtype = desc.split()[0].rstrip(",:;")
        # The header's entry starts with the type; the table has a column for it.
        desc = re.sub(r"^" + re.escape(mtype.split(" ")[0]) + r"[,:;]?\s*", "", desc)
        rows.append(f"| {shown} | {direction} | {mtype} | {cell(desc)} |")
    services = ["| service | type | request | what |", "|---|---|---|---|"]
    for m in re.finditer(r'(\w+)\.advertiseService\(\s*"([^"]+)",\s*&\w+::(\w+)', code):
        sig = re.search(r"bool \w+::" + m.group(3) + r"\(([\w:]+)::Request", code)
        stype = sig.group(1).replace("::", "/") if sig else "-"
        services.append(f"| `~{m.group(2)}` | {stype} | `{srv_request(stype)}` | "
                        f"{cell(text.get(m.group(2), ''))} |")
    if "dynamic_reconfigure::Server" in code:
        services.append("| `~set_parameters` | dynamic_reconfigure/Reconfigure | - | the live "
                        "settings below (rqt_reconfigure, `dynparam`) |")
    return rows, services


def reconfigure_table(path):
    rows = ["| setting | type | default | min | max | what |", "|---|---|---|---|---|---|"]
    text = re.sub(r"\s*\n\s*", " ", read(path))
    names = []
    for m in re.finditer(r'gen\.add\("(\w+)", (\w+)_t, 0, "([^"]*)"((?:,\s*[^,)]+)*)\)', text):
        extra = [x.strip() for x in m.group(4).split(",") if x.strip()]
        default, lo, hi = (extra + ["-", "-", "-"])[:3]
        rows.append(f"| `{m.group(1)}` | {m.group(2)} | {default.lower()} | {lo} | {hi} | "
                    f"{cell(m.group(3))} |")
        names.append(m.group(1))
    return rows, names


def launch_arguments(path):
    text = read(path)
    usage = re.search(r"<!--(.*?)-->", text, re.S).group(1)
    rows = ["What the launch file's own comment says:", ""]
    rows += ["> " + line.strip() for line in usage.strip().splitlines()] + [""]
    rows += ["| argument | default | what |", "|---|---|---|"]
    for m in re.finditer(r'((?:<!--(?:(?!-->).)*-->\s*)?)<arg name="(\w+)" default="([^"]*)"/>'
                         r'[ \t]*(<!--(.*?)-->)?', text, re.S):
        comment = (m.group(5) or "").strip()
        before = re.findall(r"<!--(.*?)-->", m.group(1), re.S)
        if not comment and before and not before[-1].lstrip().startswith("roslaunch"):
            comment = before[-1].strip()
        default = re.sub(r"\$\(find prospec\)", "<pkg>", m.group(3)) or '""'
        rows.append(f"| `{m.group(2)}` | `{default}` | {cell(' '.join(comment.split()))} |")
    return rows


def summary():
    """One row per node for the README: its topics, services and how many parameters."""
    rows = ["| node | publishes | subscribes (`<~p>`: the topic parameter p names) | services | "
            "main parameters and their defaults |", "|---|---|---|---|---|"]
    for node in NODES:
        topics, services = topics_and_services(node)
        params, names = parameters_table(node)
        defaults = {}
        for line in params:
            c = [x.strip() for x in re.split(r"(?<!\\)\|", line.strip("|"))]
            if len(c) == 7 and c[0].startswith("`"):
                defaults[c[0].strip("`")] = c[2] if c[2] != "-" else c[3]
        cells = {"published": [], "subscribed": []}
        for line in topics[2:]:
            name, direction = [c.strip() for c in line.strip("|").split("|")][:2]
            # "the topic `~image_topic` names" in short: the topic a parameter names
            name = re.sub(r"the topic `(~\w+)` names", r"`<\1>`", name)
            cells[direction].append(name)
        srv = [line.split("|")[1].strip() for line in services[2:]]
        anchor = node["name"].replace("_", "_")
        rows.append(f"| [{node['name']}](docs/nodes.md#{anchor}) | {', '.join(cells['published'])} | "
                    f"{', '.join(cells['subscribed'])} | {', '.join(srv)} | "
                    + ", ".join(f"`{n}` {defaults[n]}" for n in node["main"])
                    + f"; {len(names)} in all |")
    return rows


def fill_summary(text):
    """README.md with its node_reference block regenerated."""
    begin, end = "<!-- node_reference: summary -->", "<!-- end node_reference -->"
    if begin not in text or end not in text:
        raise ReferenceError(f"no {begin} ... {end} block")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + begin + "\n" + "\n".join(summary()) + "\n" + end + tail


def page():
    out = ["# Node reference", "",
           "Generated by `scripts/node_reference.py --write docs/nodes.md` from the nodes' "
           "code, headers, config/agent.yaml, the launch files and cfg/Agent.cfg; the test "
           "`node_reference` fails when this page and the code differ. Names with `~` are "
           "private to the node (`/prospec/...` for the agent of train.launch). Only what the "
           "code reads is listed; its comments say why each value is what it is.", ""]
    for node in NODES:
        topics, services = topics_and_services(node)
        params, _ = parameters_table(node)
        out += [f"## {node['name']}", "", "### Topics", ""] + topics + ["", "### Services", ""]
        out += services + ["", "### Parameters", ""] + params + [""]
        if node.get("reconfigure"):
            rows, _ = reconfigure_table(node["reconfigure"])
            out += ["### Live settings (dynamic_reconfigure)", "",
                    f"From `{node['reconfigure']}`. The node lowers the maxima of k and t to "
                    "`~max_planner_candidates` and `~max_planner_horizon`.", ""] + rows + [
                        "", "rqt_reconfigure and rqt_robot_monitor on a running train.launch "
                        "(`scripts/screenshot_rqt.sh`):", "",
                        "![rqt_reconfigure and rqt_robot_monitor on train.launch]"
                        "(screenshot_rqt.png)", ""]
    out += [f"## {os.path.basename(LAUNCH_ARGS)} arguments", "",
            f"From `{LAUNCH_ARGS}` (train_walker.launch is the same file under its old name). "
            "An empty default keeps the config's value.", ""] + launch_arguments(LAUNCH_ARGS)
    return "\n".join(out) + "\n"


def main(argv):
    global ROOT
    if len(argv) >= 2 and argv[0] == "--root":  # another tree (the test's made-up copies)
        ROOT, argv = os.path.abspath(argv[1]), argv[2:]
    try:
        text = page()
        if len(argv) == 3 and argv[0] in ("--write", "--check"):  # the README's summary too
            with open(argv[2]) as f:
                readme = f.read()
            new = fill_summary(readme)
            if argv[0] == "--write" and new != readme:
                with open(argv[2], "w") as f:
                    f.write(new)
            elif argv[0] == "--check" and new != readme:
                print(f"node_reference: {argv[2]}'s node table differs from the code; run "
                      f"scripts/node_reference.py --write {argv[1]} {argv[2]}", file=sys.stderr)
                return 1
            argv = argv[:2]
    except (ReferenceError, OSError, yaml.YAMLError, ET.ParseError) as e:
        print(f"node_reference: {e}", file=sys.stderr)
        return 1
    if len(argv) == 0:
        sys.stdout.write(text)
        return 0
    if len(argv) == 2 and argv[0] == "--write":
        with open(argv[1], "w") as f:
            f.write(text)
        return 0
    if len(argv) == 2 and argv[0] == "--check":
        try:
            with open(argv[1]) as f:
                have = f.read()
        except OSError as e:
            print(f"node_reference: {e}", file=sys.stderr)
            return 1
        if have == text:
            return 0
        a, b = have.splitlines(), text.splitlines()
        for i, (x, y) in enumerate(zip(a + [""] * len(b), b + [""] * len(a))):
            if x != y:
                print(f"node_reference: {argv[1]} differs from the code at line {i + 1}:\n"
                      f"  page: {x}\n  code: {y}\n"
                      f"run scripts/node_reference.py --write {argv[1]}", file=sys.stderr)
                return 1
    print(__doc__.split("\n\n")[1], file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
