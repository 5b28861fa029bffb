#!/usr/bin/env python3
"""Soak benchmark of the ROS pair (issue 12): train.launch with the tiny test config for
--minutes, while this script calls the agent's services in a loop (planner parameters, good and
bad; checkpoints saved with and without the replay, and loaded back), and kills the simulator
with SIGKILL now and then (train.launch respawns it). It records, as it goes (each row flushed,
so a run cut short keeps what it measured):

  rss.csv     every --sample-every s: the agent's and the simulator's resident memory, the
              agent's counters, kills, saves and loads so far;
  stalls.csv  every gap longer than --stall s between two consecutive agent steps (new answers
              on the simulator's action topic) while the simulator is alive, with what the
              script was doing during it; gaps across a kill are the restart's recovery and go
              to events.csv instead;
  events.csv  every service call (its answer, its time), kill and recovery;

and at the end summary.json and rss.png (gnuplot). --report DIR recomputes both from the CSVs
of a run (also one that was cut short). Needs the package's environment (devel or install
space) and runs its own ROS master on a free port:

  . scripts/env.sh && . build/prospec/devel/setup.bash
  nice -n 5 scripts/bench_soak.py --minutes 30 --out runs/soak_issue12
"""
import argparse
import csv
import json
import os
import random
import signal
import socket
import subprocess
import sys
import threading
import time
import xmlrpc.client

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def free_port():
    s = socket.socket()
    s.bind(("", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def rss_mib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


class CsvLog:
    """A CSV file written row by row, each row flushed to disk."""

    def __init__(self, path, header):
        self.file = open(path, "w", newline="")
        self.writer = csv.writer(self.file)
        self.writer.writerow(header)
        self.file.flush()
        self.lock = threading.Lock()

    def row(self, *values):
        with self.lock:
            self.writer.writerow(values)
            self.file.flush()
            os.fsync(self.file.fileno())


class Soak:
    def __init__(self, args):
        self.args = args
        self.rng = random.Random(args.seed)
        self.out = os.path.abspath(args.out)
        os.makedirs(self.out, exist_ok=True)
        self.t0 = time.monotonic()
        self.lock = threading.Lock()
        self.last_answer = None  # monotonic time of the latest new agent step
        self.last_seq = None
        self.answers = 0
        self.kills = []  # monotonic times of the kills
        self.killed_at = None  # the latest kill, until the new simulator's first answer
        self.recovered_at = None
        self.busy = "idle"  # what the main loop is doing (for stalls.csv)
        self.busy_during_gap = set()
        self.stats = None
        self.saves = self.loads = 0
        self.rss = CsvLog(os.path.join(self.out, "rss.csv"),
                          ["t_s", "agent_rss_mib", "sim_rss_mib", "agent_steps", "max_agent_steps",
                           "updates", "episodes", "sim_kills", "saves", "loads",
                           "load_1min"])
        self.stalls = CsvLog(os.path.join(self.out, "stalls.csv"),
                             ["t_s", "seconds", "during", "load_1min"])
        self.events = CsvLog(os.path.join(self.out, "events.csv"),
                             ["t_s", "event", "ok", "seconds", "detail"])
        self.max_steps = 0

    def now(self):
        return time.monotonic() - self.t0

    # --- the pair -------------------------------------------------------------------------
    def launch(self):
        port = free_port()
        os.environ["ROS_MASTER_URI"] = f"http://localhost:{port}"
        os.environ["ROS_HOME"] = os.path.join(self.out, "ros")
        os.environ["ROS_LOG_DIR"] = os.path.join(self.out, "ros", "log")
        overrides = "[train.total_env_steps=1000000000]"
        # The launch file by its path: `roslaunch prospec train.launch` finds a second copy
        # under install/ when the devel space (the source tree) is on ROS_PACKAGE_PATH.
        cmd = ["roslaunch", "-p", str(port), os.path.join(ROOT, "launch", "train.launch"),
               "task:=walker_walk",
               "obs:=state", "robot_state_publisher:=false", f"seed:={self.args.seed}",
               f"config:={os.path.abspath(self.args.config)}", f"overrides:={overrides}",
               f"run_dir:={os.path.join(self.out, 'run')}"]
        self.events.row(f"{self.now():.2f}", "launch", 1, 0, " ".join(cmd))
        self.launch_log = open(os.path.join(self.out, "launch.log"), "w")
        self.roslaunch = subprocess.Popen(cmd, stdout=self.launch_log, stderr=subprocess.STDOUT)

    def node_pid(self, node):
        import rosgraph
        import rosnode
        try:
            uri = rosnode.get_api_uri(rosgraph.Master("/bench_soak"), node, skip_cache=True)
            if not uri:
                return None
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/bench_soak")
            return pid if code == 1 else None
        except Exception:
            return None

    def wait_pid(self, node, seconds, not_this=None):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            pid = self.node_pid(node)
            if pid and pid != not_this:
                return pid
            time.sleep(0.5)
        return None

    def on_action(self, msg):
        if msg._connection_header.get("callerid") != "/prospec":
            return
        t = time.monotonic()
        with self.lock:
            if msg.seq == self.last_seq:
                return  # an answer sent again, not a step
            restarted = self.last_seq is not None and msg.seq < self.last_seq
            self.last_seq = msg.seq
            self.answers += 1
            prev = self.last_answer
            self.last_answer = t
            during = sorted(self.busy_during_gap | {self.busy})
            self.busy_during_gap = set()
            killed_at = self.killed_at
            if killed_at is not None and restarted:
                self.killed_at = None
                self.recovered_at = t
            recovered_at = self.recovered_at
        if prev is None:
            return
        gap = t - prev
        if killed_at is not None:
            # From the kill to the first answer to the new simulator (seq from 0 again) the
            # simulator is not alive: no stall, the restart's recovery time.
            if restarted:
                self.events.row(f"{self.now():.2f}", "recovered", 1, f"{t - killed_at:.3f}",
                                f"first answer to the new simulator, seq {msg.seq}")
        elif gap > self.args.stall:
            # The first steps after a restart may wait for the new simulator's republish (its
            # subscription to the agent's actions comes up after its first observation).
            if recovered_at is not None and prev - recovered_at < 10:
                during.append("after_restart")
            self.stalls.row(f"{prev - self.t0:.2f}", f"{gap:.3f}", "+".join(during),
                            f"{os.getloadavg()[0]:.2f}")

    def on_stats(self, msg):
        with self.lock:
            self.stats = msg
            self.max_steps = max(self.max_steps, msg.agent_steps)

    def set_busy(self, what):
        with self.lock:
            self.busy = what
            self.busy_during_gap.add(what)

    # --- what runs alongside ----------------------------------------------------------------
    def sampler(self, agent_pid, stop):
        while not stop.is_set():
            with self.lock:
                s = self.stats
                kills = len(self.kills)
                max_steps = self.max_steps
            sim = self.sim_pid
            self.rss.row(f"{self.now():.2f}", f"{rss_mib(agent_pid):.1f}",
                         f"{rss_mib(sim) if sim else float('nan'):.1f}",
                         s.agent_steps if s else 0, max_steps, s.updates if s else 0,
                         s.episode if s else 0, kills, self.saves, self.loads,
                         f"{os.getloadavg()[0]:.2f}")
            stop.wait(self.args.sample_every)

    def call(self, name, proxy, expect_ok, **request):
        self.set_busy(name)
        start = time.monotonic()
        ok, detail = False, ""
        try:
            res = proxy(**request)
            ok = bool(getattr(res, "success", True))
            detail = getattr(res, "message", "") or str(res).replace("\n", " ")
        except Exception as e:  # a service that fails to answer is a finding, not a crash
            detail = f"call failed: {e}"
        took = time.monotonic() - start
        self.set_busy("idle")
        verdict = ok == expect_ok
        self.events.row(f"{self.now():.2f}", name, int(ok), f"{took:.3f}",
                        ("" if verdict else "UNEXPECTED: ") + detail[:200])
        return ok

    def kill_sim(self):
        pid = self.sim_pid
        if not pid:
            return
        self.set_busy("kill")
        with self.lock:
            self.kills.append(time.monotonic())
            self.killed_at = self.kills[-1]
        try:
            os.kill(pid, signal.SIGKILL)
            self.events.row(f"{self.now():.2f}", "kill_sim", 1, 0, f"SIGKILL pid {pid}")
        except OSError as e:
            self.events.row(f"{self.now():.2f}", "kill_sim", 0, 0, str(e))
        new = self.wait_pid("/mujoco_sim", 60, not_this=pid)
        self.events.row(f"{self.now():.2f}", "sim_respawned", int(new is not None), 0,
                        f"pid {new}")
        self.sim_pid = new or pid
        self.set_busy("idle")

    def run(self):
        self.launch()
        import rospy
        from prospec.msg import Action, TrainingStats
        from prospec.srv import (GetPlannerParams, LoadCheckpoint, SaveCheckpoint,
                                 SetPlannerParams)
        agent_pid = self.wait_pid("/prospec", 120)
        self.sim_pid = self.wait_pid("/mujoco_sim", 60)
        if not agent_pid or not self.sim_pid:
            print("the pair did not come up; see launch.log", file=sys.stderr)
            self.roslaunch.send_signal(signal.SIGINT)
            return 1
        rospy.init_node("bench_soak", anonymous=False, disable_signals=True)
        rospy.Subscriber("/mujoco_sim/action", Action, self.on_action, queue_size=1000,
                         tcp_nodelay=True)
        rospy.Subscriber("/prospec/training_stats", TrainingStats, self.on_stats, queue_size=10)
        for srv in ("save_checkpoint", "load_checkpoint", "set_planner_params",
                    "get_planner_params"):
            rospy.wait_for_service(f"/prospec/{srv}", timeout=120)
        save = rospy.ServiceProxy("/prospec/save_checkpoint", SaveCheckpoint, persistent=False)
        load = rospy.ServiceProxy("/prospec/load_checkpoint", LoadCheckpoint)
        set_planner = rospy.ServiceProxy("/prospec/set_planner_params", SetPlannerParams)
        get_planner = rospy.ServiceProxy("/prospec/get_planner_params", GetPlannerParams)
        stop = threading.Event()
        threading.Thread(target=self.sampler, args=(agent_pid, stop), daemon=True).start()
        self.events.row(f"{self.now():.2f}", "pids", 1, 0,
                        f"agent {agent_pid}, simulator {self.sim_pid}")

        a = self.args
        end = time.monotonic() + a.minutes * 60
        ckpt = os.path.join(self.out, "ckpt_replay")
        next_service = next_save = time.monotonic() + 5
        next_load = next_save + a.checkpoint_every / 2
        next_kill = time.monotonic() + a.kill_every * self.rng.uniform(0.5, 1.5)
        saved_with_replay = False
        cycle = 0
        while time.monotonic() < end and self.roslaunch.poll() is None:
            t = time.monotonic()
            if t >= next_kill:
                self.kill_sim()
                next_kill = time.monotonic() + a.kill_every * self.rng.uniform(0.5, 1.5)
            elif t >= next_save:
                with_replay = (self.saves % 2 == 0)
                path = ckpt if with_replay else os.path.join(self.out, "ckpt_noreplay")
                if self.call("save_checkpoint" + ("+replay" if with_replay else ""), save, True,
                             path=path, include_replay=with_replay):
                    saved_with_replay = saved_with_replay or with_replay
                self.saves += 1
                next_save = time.monotonic() + a.checkpoint_every
            elif t >= next_load and saved_with_replay:
                self.call("load_checkpoint", load, True, path=ckpt)
                self.loads += 1
                next_load = time.monotonic() + a.checkpoint_every
            elif t >= next_service:
                kind = cycle % 4
                cycle += 1
                if kind == 0:
                    self.call("get_planner_params", get_planner, True)
                elif kind == 1:
                    self.call("set_planner_params", set_planner, True,
                              k=self.rng.randint(1, 8), t=self.rng.randint(1, 6))
                elif kind == 2:
                    self.call("set_planner_params(bad)", set_planner, False,
                              k=self.rng.choice([0, -3, 1000]), t=2)
                else:
                    self.call("load_checkpoint(bad)", load, False,
                              path=os.path.join(self.out, "no_such_checkpoint"))
                next_service = time.monotonic() + a.service_every
            time.sleep(0.05)
        crashed = self.roslaunch.poll() is not None
        # The end: Ctrl-C to roslaunch, as a user stops it; the agent must be gone in time.
        start = time.monotonic()
        if not crashed:
            self.roslaunch.send_signal(signal.SIGINT)
        while os.path.exists(f"/proc/{agent_pid}") and time.monotonic() - start < 30:
            time.sleep(0.05)
        self.events.row(f"{self.now():.2f}", "stop", int(not crashed),
                        f"{time.monotonic() - start:.3f}",
                        "roslaunch ended early" if crashed else "SIGINT to roslaunch: agent gone")
        stop.set()
        try:
            self.roslaunch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.roslaunch.kill()
        rospy.signal_shutdown("done")
        report(self.out, a.stall, a.replay_capacity)
        return 1 if crashed else 0


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def slope_per_10min(points):
    """Least-squares slope of (t_s, value) in value per 10 minutes."""
    n = len(points)
    if n < 2:
        return float("nan")
    mt = sum(p[0] for p in points) / n
    mv = sum(p[1] for p in points) / n
    den = sum((p[0] - mt) ** 2 for p in points)
    return float("nan") if den == 0 else 600 * sum((p[0] - mt) * (p[1] - mv)
                                                    for p in points) / den


def report(out, stall_s, capacity):
    rows = [r for r in read_csv(os.path.join(out, "rss.csv"))
            if r["agent_rss_mib"] != "nan" and int(r["agent_steps"]) > 0]
    stalls = read_csv(os.path.join(out, "stalls.csv"))
    events = read_csv(os.path.join(out, "events.csv"))
    s = {"duration_min": round(float(rows[-1]["t_s"]) / 60, 1) if rows else 0,
         "stall_threshold_s": stall_s, "replay_capacity": capacity}
    if rows:
        # Full from the first sample with the capacity's worth of transitions on (loads of
        # checkpoints saved after that restore a full replay).
        first_full = next((i for i, r in enumerate(rows) if int(r["agent_steps"]) >= capacity),
                          None)
        full = rows[first_full:] if first_full is not None else []
        s["agent_rss_mib_first"] = float(rows[0]["agent_rss_mib"])
        s["agent_rss_mib_end"] = float(rows[-1]["agent_rss_mib"])
        s["agent_rss_mib_max"] = max(float(r["agent_rss_mib"]) for r in rows)
        s["final_agent_steps"] = int(rows[-1]["agent_steps"])
        s["final_updates"] = int(rows[-1]["updates"])
        if full:
            s["replay_full_at_min"] = round(float(full[0]["t_s"]) / 60, 2)
            s["agent_rss_mib_at_replay_full"] = float(full[0]["agent_rss_mib"])
            values = [float(r["agent_rss_mib"]) for r in full]
            s["agent_rss_mib_after_full_min_max"] = [min(values), max(values)]
            s["agent_rss_mib_per_10min_after_full"] = round(
                slope_per_10min([(float(r["t_s"]), float(r["agent_rss_mib"])) for r in full]), 2)
            # the second half alone: growth that settles shows here as a smaller slope
            half = full[len(full) // 2:]
            s["agent_rss_mib_per_10min_second_half"] = round(
                slope_per_10min([(float(r["t_s"]), float(r["agent_rss_mib"])) for r in half]), 2)
    s["stalls"] = len(stalls)
    s["stall_max_s"] = max((float(r["seconds"]) for r in stalls), default=0.0)
    steady = [r for r in stalls if "after_restart" not in r["during"]]
    s["stalls_not_after_restart"] = len(steady)
    s["stall_max_s_not_after_restart"] = max((float(r["seconds"]) for r in steady), default=0.0)
    if rows:
        loads = [float(r["load_1min"]) for r in rows if r.get("load_1min")]
        s["machine_load_1min_mean"] = round(sum(loads) / len(loads), 2) if loads else None
    s["stalls_by_activity"] = {}
    for r in stalls:
        s["stalls_by_activity"][r["during"]] = s["stalls_by_activity"].get(r["during"], 0) + 1
    kills = [e for e in events if e["event"] == "kill_sim"]
    recovered = [float(e["seconds"]) for e in events if e["event"] == "recovered"]
    s["sim_kills"] = len(kills)
    s["recoveries_s"] = recovered
    calls = [e for e in events if e["event"] not in ("launch", "pids", "kill_sim",
                                                     "sim_respawned", "recovered", "stop")]
    s["service_calls"] = len(calls)
    s["unexpected_service_answers"] = sum(1 for e in calls if e["detail"].startswith("UNEXPECTED"))
    by = {}
    for e in calls:
        by.setdefault(e["event"], []).append(float(e["seconds"]))
    s["service_seconds_max"] = {k: round(max(v), 3) for k, v in by.items()}
    stop = [e for e in events if e["event"] == "stop"]
    if stop:
        s["stop_seconds"] = float(stop[-1]["seconds"])
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(s, f, indent=1)
    print(json.dumps(s, indent=1))
    plot(out, s, events)
    return s


def plot(out, s, events):
    t0 = [float(e["t_s"]) / 60 for e in events if e["event"] == "kill_sim"]
    arrows = "".join(f"set arrow from {t},graph 0 to {t},graph 1 nohead lc rgb '#bbbbbb'\n"
                     for t in t0)
    full = s.get("replay_full_at_min")
    if full is not None:
        arrows += f"set arrow from {full},graph 0 to {full},graph 1 nohead dt 2 lc rgb 'red'\n"
    script = ("set terminal pngcairo noenhanced size 900,480\n"
              f"set output '{os.path.join(out, 'rss.png')}'\n"
              "set datafile separator ','\n"
              "set title 'soak: agent resident memory (grey: simulator killed; red dashes: "
              "replay full)'\n"
              "set xlabel 'minutes'\nset ylabel 'agent RSS (MiB)'\nset y2label 'agent steps'\n"
              "set y2tics\nset ytics nomirror\nset key left top\nset grid\n" + arrows +
              f"plot '{os.path.join(out, 'rss.csv')}' every ::1 using ($1/60):2 with lines lw 2 "
              "title 'agent RSS', '' every ::1 using ($1/60):4 axes x1y2 with lines lc rgb "
              "'#888888' title 'agent steps'\n")
    try:
        subprocess.run(["gnuplot"], input=script, text=True, check=False)
    except OSError:
        print("gnuplot not found: no rss.png", file=sys.stderr)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--minutes", type=float, default=30)
    p.add_argument("--out", default=os.path.join(ROOT, "runs", "soak"))
    p.add_argument("--config", default=os.path.join(ROOT, "test", "agent", "small_state.yaml"))
    p.add_argument("--replay-capacity", type=int, default=5000,
                   help="the config's replay.capacity (when the replay is full)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--sample-every", type=float, default=5.0)
    p.add_argument("--service-every", type=float, default=2.0)
    p.add_argument("--checkpoint-every", type=float, default=60.0)
    p.add_argument("--kill-every", type=float, default=240.0,
                   help="mean s between simulator kills (each 0.5-1.5 times this)")
    p.add_argument("--stall", type=float, default=1.0, help="a gap longer than this is a stall")
    p.add_argument("--report", metavar="DIR", help="only recompute summary.json and rss.png")
    a = p.parse_args()
    if a.minutes <= 0 or a.sample_every <= 0 or a.service_every <= 0 or a.kill_every <= 0:
        p.error("--minutes, --sample-every, --service-every and --kill-every must be > 0")
    if a.report:
        report(a.report, a.stall, a.replay_capacity)
        return 0
    return Soak(a).run()


if __name__ == "__main__":
    sys.exit(main())
