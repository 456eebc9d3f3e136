#!/usr/bin/env python3
"""Every shell command in the docs (README.md, docs/*.md, the module READMEs) is run here, or
stands for a named test that runs it, so a command a reader copies works.

Commands are the lines of fenced blocks and 4-space indented blocks that start like a command
(a tool, a build/ or scripts/ path, cmake, ctest, ...), with backslash continuations joined and a
trailing "# comment" dropped. Each must be in COMMANDS below, which says how it is checked:

  run        executed (through bash, in a scratch folder) with the placeholders of the docs
             replaced: the 4 s office bundle made here for BUNDLE / out/office-seed1, its
             odometry for DIR / ODOM, ...; must exit 0
  configure  a cmake configure into a scratch build folder (the options must be accepted; "| T":
             and the build it configures has target T)
  ctest      the named ctest test runs exactly this (it must exist in this build)
  bench      a benchmark binary or script: it must exist and start (--benchmark_list_tests, bash -n);
             benchmarks are not run by tests (their figures come from bench/)
  evo        evo is not in Debian 12: the command is checked against evo's documented options
             (evo/main_ape_parser.py, main_rpe_parser.py), and run where evo is installed
  real       needs ../shared/data/real: run when it is there, reported as skipped otherwise
  ci         scripts/test.sh: what CI runs (.ci/run), this test included

A command found in the docs but not in COMMANDS, or one in COMMANDS no longer in the docs, fails
the test: the table and the docs stay in step.

usage: doc_commands_test.py SOURCE_DIR BUILD_DIR
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

COMMAND_START = re.compile(
    r"^(\./|build/|build-\w+/|scripts/|bench/|tests/|armap-|cmake|ctest|ninja|capinfos|tshark|log2asc|evo_|pcl_|"
    r"/usr/bin/python3|python3|CC=|ARMAP_\w+=)")

DIAGRAM = re.compile("[\u2500-\u257f\u25b2-\u25c0]")  # box drawing and arrows: a data-flow figure

# command text as in the docs -> (kind, what to run or which test)
COMMANDS = {
    # README.md: set up, standard tools
    "./scripts/run-default.sh": ("ci", "its steps are the sim/check/odom/eval commands run below"),
    "./scripts/test.sh": ("ci", ".ci/run"),
    "scripts/sanitizers.sh": ("ci", "scripts/test.sh runs it after the main tests"),
    "capinfos out/office-seed1/lidar.pcap": ("run", "capinfos {bundle}/lidar.pcap"),
    "tshark -r out/office-seed1/lidar.pcap -c 5": ("run", "tshark -r {bundle}/lidar.pcap -c 5"),
    "log2asc -I out/office-seed1/can.log can0 | head": ("run", "log2asc -I {bundle}/can.log can0 | head"),
    # README.md: benchmarks
    "build/bench/raycast_bench": ("bench", "{build}/bench/raycast_bench"),
    "build/bench/lidar_sim_bench": ("bench", "{build}/bench/lidar_sim_bench"),
    "build/bench/camera/camera_render_bench": ("bench", "{build}/bench/camera/camera_render_bench"),
    "bench/sim_speed.sh build 60": ("bench", "{source}/bench/sim_speed.sh"),
    "bench/mesh/ar_map_stages.sh build 60": ("bench", "{source}/bench/mesh/ar_map_stages.sh"),
    "build/bench/drivers/robosense_bench": ("bench", "{build}/bench/drivers/robosense_bench"),
    "build/bench/drivers/xsens_bench": ("bench", "{build}/bench/drivers/xsens_bench"),
    "build/bench/drivers/timeserver_bench": ("bench", "{build}/bench/drivers/timeserver_bench"),
    "build/bench/drivers/net_bench": ("bench", "{build}/bench/drivers/net_bench"),
    "build/bench/odometry/odometry_bench": ("bench", "{build}/bench/odometry/odometry_bench"),
    "build/bench/odometry/odometry_oracle --bundle DIR":
        ("run", "{build}/bench/odometry/odometry_oracle --bundle {bundle} --seconds 2"),
    "build/bench/features/features_bench": ("bench", "{build}/bench/features/features_bench"),
    "build/bench/registration/registration_bench": ("bench", "{build}/bench/registration/registration_bench"),
    "build/bench/gicp/gicp_bench": ("bench", "{build}/bench/gicp/gicp_bench"),
    "build/bench/clock/clock_bench": ("bench", "{build}/bench/clock/clock_bench"),
    # core/stable_map/README.md, README.md: the map-fusion evaluation
    "build/bench/stable_map/stable_map_eval BUNDLE ODOM_DIR --poses truth":
        ("run", "{build}/bench/stable_map/stable_map_eval {bundle} {odom} --poses truth"),
    "build/bench/stable_map/stable_map_eval BUNDLE ODOM_DIR --poses truth|odometry [--only A,B] [--json F]":
        ("run", "{build}/bench/stable_map/stable_map_eval {bundle} {odom} --poses odometry --json {work}/fusion.json"),
    "build/bench/stable_map/stable_map_eval BUNDLE ODOM_DIR --fuse-only --only loam,stable-scans-t2":
        ("run", "{build}/bench/stable_map/stable_map_eval {bundle} {odom} --fuse-only --only loam,stable-scans-t2"),
    "scripts/stable-map-eval.sh": ("bench", "{source}/scripts/stable-map-eval.sh"),
    # core/global_opt/README.md: the global optimisation's evaluation
    "build/bench/global_opt/global_opt_eval BUNDLE [ODOM_DIR] [--no-mount-calibration] [--loops truth|gicp] [--out DIR]":
        ("run", "{build}/bench/global_opt/global_opt_eval {bundle} {odom} --loops truth --out {work}/global-opt"),
    "bench/global_opt/run_walk.sh office 1 180 /tmp/go": ("bench", "{source}/bench/global_opt/run_walk.sh"),
    "scripts/stable-map-eval.sh --scenes \"office campus corridor_ring\" --seeds \"1 2\" --duration 60":
        ("bench", "{source}/scripts/stable-map-eval.sh"),
    "cmake --build build -j2 --target armap-sim armap-odom stable_map_eval":
        ("ctest", "test_stable_map_fusion"),
    "scripts/odom-accuracy.sh": ("bench", "{source}/scripts/odom-accuracy.sh"),
    # core/loop/README.md
    "scripts/loop-precision.sh": ("bench", "{source}/scripts/loop-precision.sh"),
    "scripts/loop-precision.sh --seeds \"1 2\" --inject 20": ("bench", "{source}/scripts/loop-precision.sh"),
    "build/bench/loop/loop_precision BUNDLE ODOM_DIR [--inject-wrong N] [--json F] [--rows]":
        ("run", "{build}/bench/loop/loop_precision {bundle} {odom} --inject-wrong 3 --json {work}/loops.json --rows"),
    "build/bench/loop/loop_precision BUNDLE ODOM_DIR --inject-wrong 20 --no-odometry-check":
        ("run", "{build}/bench/loop/loop_precision {bundle} {odom} --inject-wrong 20 --no-odometry-check"),
    "cmake --build build -j2 --target armap-sim armap-odom loop_precision":
        ("ctest", "test_loop_verifier"),
    # docs/faults.md
    "armap-replay BUNDLE --with-daemon --record DIR --fault KIND@TIME[:KEY=VALUE,...] [--fault ...]":
        ("ctest", "hil_fault_lidar_loss"),
    "armap-replay BUNDLE --with-daemon --record DIR --faults FILE": ("ctest", "test_tools_armap_replay_with_daemon"),
    "tests/daemon/run_in_netns.sh /usr/bin/python3 bench/daemon/soak.py --minutes 30 --speed 4":
        ("bench", "{source}/bench/daemon/soak.py"),
    "bench/daemon/daemon_replay_bench.py --speeds 1,5,6":
        ("bench", "{source}/bench/daemon/daemon_replay_bench.py"),
    "bench/daemon/daemon_replay_bench.py --duration 1800 --speeds 6 --soak":
        ("bench", "{source}/bench/daemon/daemon_replay_bench.py"),
    "build/bench/daemon/spsc_ring_bench": ("bench", "{build}/bench/daemon/spsc_ring_bench"),
    "build/bench/daemon/lidar_receive_bench": ("bench", "{build}/bench/daemon/lidar_receive_bench"),
    # README.md: build options
    "cmake -S . -B build -G Ninja -DARMAP_WERROR=ON": ("configure", "-DARMAP_WERROR=ON"),
    "cmake -S . -B build-asan -G Ninja -DARMAP_SANITIZER=address,undefined":
        ("configure", "-DARMAP_SANITIZER=address,undefined"),
    "cmake -S . -B build-tsan -G Ninja -DARMAP_SANITIZER=thread -DCMAKE_CXX_COMPILER=clang++":
        ("configure", "-DARMAP_SANITIZER=thread -DCMAKE_CXX_COMPILER=clang++"),
    "CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DARMAP_FUZZ=ON -DARMAP_SANITIZER=address,undefined":
        ("configure", "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DARMAP_FUZZ=ON "
                      "-DARMAP_SANITIZER=address,undefined"),
    "cmake --install build --prefix /opt/armap": ("ctest", "test_tools_install"),
    # docs/odometry.md
    "armap-odom BUNDLE -o DIR": ("run", "armap-odom {bundle} -o {work}/odom-doc --quiet"),
    "armap-odom FILE.pcap --lidar lidar_h [--msop-port N --difop-port N] -o DIR":
        ("run", "armap-odom {bundle}/lidar.pcap --rig {source}/firmware_config/rig.yaml --lidar lidar_h "
                "-o {work}/odom-pcap --quiet"),
    "armap-eval BUNDLE DIR": ("run", "armap-eval {bundle} {odom}"),
    # core/eval/README.md
    "armap-eval --ref REF.tum --est EST.tum [--align se3|sim3|none] [--segment 10] [--delta 1] "
    "[--max-gap 0.02] [--json OUT.json] [--aligned OUT.tum]":
        ("run", "armap-eval --ref {bundle}/ground_truth/trajectory.tum --est {odom}/trajectory.tum --align sim3 "
                "--segment 5 --delta 1 --max-gap 0.02 --json {work}/e.json --aligned {work}/a.tum"),
    "armap-eval BUNDLE_DIR ODOM_DIR": ("run", "armap-eval {bundle} {odom}"),
    # core/render/README.md: the mapper's top view on a real map
    "build/bench/render/topview_bench /tmp/mapeval/office1-odom/map.ply /tmp/mapeval/office1-odom/trajectory.tum "
    "/tmp/mapeval/topview.png --clip-above 1.5":
        ("run", "{build}/bench/render/topview_bench {odom}/map.ply {odom}/trajectory.tum {work}/topview.png "
                "--clip-above 1.5"),
    # core/eval/README.md: the map metric (armap-eval map, and the whole run with the map's ICP)
    "armap-eval map --gt BUNDLE/ground_truth/map.ply --est DIR/map.ply --align --out DIR":
        ("run", "armap-eval map --gt {bundle}/ground_truth/map.ply --est {odom}/map.ply --align --out {work}/mapeval "
                "--quiet"),
    "armap-eval BUNDLE DIR --map-icp": ("run", "armap-eval {bundle} {odom} --map-icp --quiet"),
    "build/tools/armap-sim --scene office --seed 1 --duration 120 --out /tmp/mapeval/office1":
        ("run", "{build}/tools/armap-sim --scene office --seed 1 --duration 4 --map-spacing 0.2 "
                "--out {work}/mapeval-office --quiet"),
    "build/tools/armap-odom /tmp/mapeval/office1 -o /tmp/mapeval/office1-odom --no-scans":
        ("run", "{build}/tools/armap-odom {work}/mapeval-office -o {work}/mapeval-office-odom --no-scans --quiet"),
    "build/tools/armap-eval map --gt /tmp/mapeval/office1/ground_truth/map.ply --est /tmp/mapeval/office1-odom/map.ply "
    "--align --out /tmp/mapeval/mapmode":
        ("run", "{build}/tools/armap-eval map --gt {work}/mapeval-office/ground_truth/map.ply "
                "--est {work}/mapeval-office-odom/map.ply --align --out {work}/mapeval-mapmode --quiet"),
    "build/tools/armap-eval /tmp/mapeval/office1 /tmp/mapeval/office1-odom":
        ("run", "{build}/tools/armap-eval {work}/mapeval-office {work}/mapeval-office-odom --quiet"),
    # docs/mapping.md: the offline mapping on a short office walk
    "build/tools/armap-sim --scene office --seed 1 --duration 60 --out /tmp/office1":
        ("run", "{build}/tools/armap-sim --scene office --seed 1 --duration 8 --map-spacing 0.2 "
                "--out {work}/mapping-office --quiet"),
    "build/tools/armap-map /tmp/office1 -o /tmp/office1-map":
        ("run", "{build}/tools/armap-map {work}/mapping-office -o {work}/mapping-office-map --quiet"),
    "build/tools/armap-eval /tmp/office1 /tmp/office1-map":
        ("run", "{build}/tools/armap-eval {work}/mapping-office {work}/mapping-office-map --quiet"),
    "scripts/mapping-compare.sh /tmp/office1 /tmp/office1-cmp": ("bench", "{source}/scripts/mapping-compare.sh"),
    # core/global_opt/README.md "The IMU mount": the estimate on a trajectory in the rig's base
    "build/tools/armap-map /tmp/office1 -o /tmp/office1-rig --no-imu-mount":
        ("run", "{build}/tools/armap-sim --scene office --seed 1 --duration 8 --map-spacing 0.2 --out {work}/imu-office "
                "--quiet && {build}/tools/armap-map {work}/imu-office -o {work}/imu-office-rig --no-imu-mount --quiet"),
    "build/bench/global_opt/imu_mount_eval /tmp/office1 /tmp/office1-rig/trajectory.tum":
        ("run", "{build}/bench/global_opt/imu_mount_eval {work}/imu-office {work}/imu-office-rig/trajectory.tum"),
    "evo_ape tum REF.tum EST.tum -a -r trans_part": ("evo", "evo_ape tum {ref} {est} -a -r trans_part"),
    "evo_ape tum REF.tum EST.tum -as -r angle_deg": ("evo", "evo_ape tum {ref} {est} -as -r angle_deg"),
    "evo_rpe tum REF.tum EST.tum -a --delta 10 --delta_unit f --all_pairs -r trans_part":
        ("evo", "evo_rpe tum {ref} {est} -a --delta 10 --delta_unit f --all_pairs -r trans_part"),
    "armap-eval sharpness ODOM_DIR [--radius 0.15] [--ply MAP.ply] [--json OUT.json]":
        ("run", "armap-eval sharpness {odom} --radius 0.15 --ply {work}/s.ply --json {work}/s.json"),
    "armap-eval BUNDLE ODOM --aligned /tmp/aligned.tum": ("run", "armap-eval {bundle} {odom} --aligned {work}/aligned.tum"),
    "scripts/plot_topview.py --cloud BUNDLE/ground_truth/map.ply --zmax 1.5 --traj BUNDLE/ground_truth/trajectory.tum "
    "--traj /tmp/aligned.tum --out topview.png":
        ("run", "/usr/bin/python3 {source}/scripts/plot_topview.py --cloud {bundle}/ground_truth/map.ply --zmax 1.5 "
                "--traj {bundle}/ground_truth/trajectory.tum --traj {work}/aligned.tum --out {work}/topview.png"),
    # docs/file-formats.md
    "evo_ape tum BUNDLE/ground_truth/trajectory.tum ODOM/trajectory.tum -a -r trans_part":
        ("evo", "evo_ape tum {ref} {est} -a -r trans_part"),
    "evo_rpe tum BUNDLE/ground_truth/trajectory.tum ODOM/trajectory.tum -a --delta 10 --delta_unit f --all_pairs "
    "-r trans_part": ("evo", "evo_rpe tum {ref} {est} -a --delta 10 --delta_unit f --all_pairs -r trans_part"),
    # core/features/README.md (the walks shortened to 3 s: the commands, not the figures, are tested)
    "build/tools/armap-sim --scene office --duration 25 --seed 2 --map-spacing 0.05 --out /tmp/feat/office":
        ("run", "{build}/tools/armap-sim --scene office --duration 3 --seed 2 --map-spacing 0.05 "
                "--out {work}/feat/office --quiet"),
    "build/tools/armap-sim --scene campus --duration 25 --seed 2 --map-spacing 0.05 --out /tmp/feat/campus":
        ("run", "{build}/tools/armap-sim --scene campus --duration 3 --seed 2 --map-spacing 0.5 "
                "--out {work}/feat/campus --quiet"),
    "build/tools/armap-sim --scene outdoor --duration 25 --seed 2 --map-spacing 0.05 --out /tmp/feat/outdoor":
        ("run", "{build}/tools/armap-sim --scene outdoor --duration 3 --seed 2 --map-spacing 0.5 "
                "--out {work}/feat/outdoor --quiet"),
    "build/tools/armap-features /tmp/feat/office --truth": ("run", "{build}/tools/armap-features {work}/feat/office --truth"),
    "build/tools/armap-features /tmp/feat/office --truth --uncapped":
        ("run", "{build}/tools/armap-features {work}/feat/office --truth --uncapped"),
    # docs/real-data-odometry.md
    "cmake --build build --target drivers_bundle_input_washing_house_odometry_test armap-eval":
        ("ctest", "drivers_bundle_input_washing_house_odometry_test"),
    "ARMAP_SHARED_DATA=$PWD/../shared/data/real ARMAP_SOURCE_DIR=$PWD ARMAP_WASHING_HOUSE_OUT=/tmp/wh "
    "build/tests/drivers/bundle_input/drivers_bundle_input_washing_house_odometry_test":
        ("real", "ARMAP_SHARED_DATA={shared} ARMAP_SOURCE_DIR={source} ARMAP_WASHING_HOUSE_OUT={work}/wh "
                 "{build}/tests/drivers/bundle_input/drivers_bundle_input_washing_house_odometry_test"),
    "build/tools/armap-eval sharpness /tmp/wh --ply /tmp/wh/accumulated.ply":
        ("real", "{build}/tools/armap-eval sharpness {work}/wh --ply {work}/wh/accumulated.ply"),
    "/usr/bin/python3 scripts/plot_topview.py --cloud /tmp/wh/accumulated.ply --traj /tmp/wh/trajectory.tum --zmax 2.0 "
    "--out docs/figures/washing_house_topview.png --title \"...\"":
        ("real", "/usr/bin/python3 {source}/scripts/plot_topview.py --cloud {work}/wh/accumulated.ply "
                 "--traj {work}/wh/trajectory.tum --zmax 2.0 --out {work}/wh.png --title test"),
    "build/tools/armap-odom ../shared/data/real/rs16-washing-house/rs16_washing_house.pcap --lidar lidar_h "
    "--msop-port 2244 --difop-port 7788 -o /tmp/wh":
        ("real", "{build}/tools/armap-odom {shared}/rs16-washing-house/rs16_washing_house.pcap "
                 "--rig {source}/firmware_config/rig.yaml --lidar lidar_h --msop-port 2244 --difop-port 7788 "
                 "-o {work}/wh-odom --quiet"),
    "cmake --build build --target test_real_kitti_pair": ("ctest", "test_real_kitti_pair"),
    "ARMAP_SHARED_DATA=$PWD/../shared/data/real build/tests/real/test_real_kitti_pair":
        ("real", "ARMAP_SHARED_DATA={shared} {build}/tests/real/test_real_kitti_pair"),
    "/usr/bin/python3 scripts/check_kitti_pair_icp.py ../shared/data/real/kitti00_pair":
        ("real", "/usr/bin/python3 {source}/scripts/check_kitti_pair_icp.py {shared}/kitti00_pair"),
    # tests/fuzz/README.md
    "ctest --test-dir build -L fuzz-regression": ("run", "ctest --test-dir {build} -L fuzz-regression"),
    "cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DARMAP_FUZZ=ON "
    "-DARMAP_SANITIZER=address,undefined":
        ("configure", "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DARMAP_FUZZ=ON "
                      "-DARMAP_SANITIZER=address,undefined"),
    "ninja -C build-fuzz fuzz_pcap_reader":
        ("configure", "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DARMAP_FUZZ=ON "
                      "-DARMAP_SANITIZER=address,undefined | fuzz_pcap_reader"),
    "tests/fuzz/run_fuzzer.sh pcap_reader 600": ("bench", "{source}/tests/fuzz/run_fuzzer.sh"),
}

# evo's documented options (evo/main_ape_parser.py and main_rpe_parser.py, the ones these docs use).
EVO_OPTIONS = {
    "evo_ape": {"-a", "--align", "-s", "--correct_scale", "-as", "-r", "--pose_relation", "--t_max_diff",
                "--n_to_align", "--align_origin", "-v", "-p", "--save_results"},
    "evo_rpe": {"-a", "--align", "-s", "--correct_scale", "-as", "-r", "--pose_relation", "-d", "--delta",
                "-u", "--delta_unit", "--all_pairs", "-t", "--delta_tol", "--t_max_diff", "-v", "-p",
                "--save_results"},
}
EVO_CHOICES = {"-r": {"full", "trans_part", "rot_part", "angle_deg", "angle_rad", "point_distance"},
               "--delta_unit": {"f", "d", "r", "m"}, "-u": {"f", "d", "r", "m"}}
EVO_VALUED = {"-r", "--pose_relation", "-d", "--delta", "-u", "--delta_unit", "-t", "--delta_tol", "--t_max_diff",
              "--n_to_align", "--save_results"}


def doc_files(source):
    files = ["README.md"] + sorted(glob.glob("docs/*.md", root_dir=source))
    files += sorted(glob.glob("*/*/README.md", root_dir=source)) + sorted(glob.glob("tests/*/README.md", root_dir=source))
    return sorted(set(files))


def extract(source):
    """(file:line, command) for every command line of the docs."""
    found = []
    for rel in doc_files(source):
        with open(os.path.join(source, rel), encoding="utf-8") as f:
            lines = f.read().split("\n")
        fence, i = False, 0
        while i < len(lines):
            line = lines[i]
            if line.startswith("```"):
                fence = not fence
                i += 1
                continue
            if fence or line.startswith("    "):
                text, start = line.strip(), i
                if COMMAND_START.match(text) and not DIAGRAM.search(text):
                    while text.endswith("\\") and i + 1 < len(lines):
                        i += 1
                        text = text[:-1].rstrip() + " " + lines[i].strip()
                    text = re.sub(r"\s+#\s.*$", "", text)  # trailing comment
                    found.append(("%s:%d" % (rel, start + 1), " ".join(text.split())))
            i += 1
    return found


def check_evo(cmd):
    words = shlex.split(cmd)
    tool = words[0]
    if tool not in EVO_OPTIONS:
        return "unknown evo tool %s" % tool
    if len(words) < 4 or words[1] != "tum":
        return "expected '%s tum REF EST [options]'" % tool
    k = 4
    while k < len(words):
        w = words[k]
        if w not in EVO_OPTIONS[tool]:
            return "%s has no option %s" % (tool, w)
        if w in EVO_VALUED:
            if k + 1 >= len(words):
                return "%s needs a value" % w
            if w in EVO_CHOICES and words[k + 1] not in EVO_CHOICES[w]:
                return "%s %s: evo accepts only %s" % (w, words[k + 1], sorted(EVO_CHOICES[w]))
            k += 1
        k += 1
    return ""


def sh(cmd, cwd, env, timeout=900):
    r = subprocess.run(["bash", "-o", "pipefail", "-c", cmd], cwd=cwd, env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=timeout)
    # `... | head` closes the pipe once it has its lines: the writer's SIGPIPE (128 + 13) is what a
    # user's shell ignores, not a failure of the command (pipefail still catches a real one).
    if r.returncode == 141 and cmd.split("|")[-1].strip().startswith("head"):
        return 0, r.stdout
    return r.returncode, r.stdout


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    source, build = (os.path.abspath(a) for a in sys.argv[1:3])
    found = extract(source)
    failures = []
    documented = {c for _, c in found}
    for where, cmd in found:
        if cmd not in COMMANDS:
            failures.append("%s: command not covered by this test (add it to COMMANDS): %s" % (where, cmd))
    for cmd in COMMANDS:
        if cmd not in documented:
            failures.append("COMMANDS lists a command no doc has any more: %s" % cmd)
    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        return 1

    shared = os.environ.get("ARMAP_SHARED_DATA", "")
    env = dict(os.environ)
    env["PATH"] = os.path.join(build, "tools") + os.pathsep + env.get("PATH", "")
    counts = {}
    with tempfile.TemporaryDirectory(prefix="armap-doc-commands-") as work:
        bundle, odom = os.path.join(work, "bundle"), os.path.join(work, "odom")
        setup = ("armap-sim --scene office --seed 1 --duration 4 --map-spacing 0.2 --out {b} --quiet && "
                 "armap-bundle check {b} > /dev/null && armap-odom {b} -o {o} --quiet > /dev/null").format(b=bundle, o=odom)
        rc, out = sh(setup, work, env)
        if rc != 0:
            print("FAIL: setting up the bundle: " + out[-2000:])
            return 1
        subst = {"bundle": bundle, "odom": odom, "work": work, "build": build, "source": source, "shared": shared,
                 "ref": os.path.join(bundle, "ground_truth", "trajectory.tum"),
                 "est": os.path.join(odom, "trajectory.tum")}
        ctest_names = sh("ctest --test-dir %s -N" % shlex.quote(build), work, env)[1]
        ran = set()
        for where, cmd in found:
            if cmd in ran:
                continue  # the same command in two docs runs once
            ran.add(cmd)
            kind, what = COMMANDS[cmd]
            what = what.format(**subst)
            status = "ran"
            if kind == "run" or (kind == "real" and shared and os.path.isdir(shared)):
                if kind == "real" and not all(os.path.exists(p) for p in re.findall(re.escape(shared) + r"/\S+", what)):
                    status = "skipped (real data not present)"
                else:
                    rc, out = sh(what, work, env)
                    if rc != 0:
                        failures.append("%s: %s\n  ran: %s\n  exit %d:\n%s" % (where, cmd, what, rc, out[-3000:]))
                        status = "FAILED"
            elif kind == "real":
                status = "skipped (ARMAP_SHARED_DATA not present)"
            elif kind == "configure":
                tmp = tempfile.mkdtemp(dir=work, prefix="configure-")
                options, _, target = what.partition(" | ")
                rc, out = sh("cmake -S %s -B %s -G Ninja -DARMAP_BUILD_BENCH=OFF %s" % (source, tmp, options), work, env)
                if rc == 0 and target:
                    rc, out = sh("ninja -C %s -t query %s" % (tmp, target), work, env)
                shutil.rmtree(tmp, ignore_errors=True)
                if rc != 0:
                    failures.append("%s: %s\n  configure failed:\n%s" % (where, cmd, out[-3000:]))
                    status = "FAILED"
            elif kind == "ctest":
                if " %s\n" % what not in ctest_names + "\n":
                    failures.append("%s: %s\n  no ctest test %s in %s" % (where, cmd, what, build))
                    status = "FAILED"
                else:
                    status = "ctest " + what
            elif kind == "bench":
                if what.endswith(".sh"):
                    rc, out = sh("bash -n %s" % what, work, env)
                elif what.endswith(".py"):
                    rc, out = sh("/usr/bin/python3 %s --help > /dev/null" % what, work, env)
                elif "/" in what:
                    rc, out = sh("%s --benchmark_list_tests > /dev/null" % what, work, env)
                else:
                    rc, out = (0, "") if shutil.which(what) else (1, what + " not installed")
                if rc != 0:
                    failures.append("%s: %s\n  does not start: %s" % (where, cmd, out[-2000:]))
                    status = "FAILED"
                else:
                    status = "starts (benchmark: not run by tests)"
            elif kind == "evo":
                why = check_evo(what)
                if why:
                    failures.append("%s: %s\n  evo would reject it: %s" % (where, cmd, why))
                    status = "FAILED"
                elif shutil.which(what.split()[0]):
                    rc, out = sh(what + " --no_warnings", work, env)
                    if rc != 0:
                        failures.append("%s: %s\n  exit %d:\n%s" % (where, cmd, rc, out[-2000:]))
                        status = "FAILED"
                else:
                    status = "options checked against evo's parser (evo not installed)"
            elif kind == "ci":
                status = "CI (%s)" % what
            counts[status.split(" (")[0]] = counts.get(status.split(" (")[0], 0) + 1
            print("%-9s %-34s %s" % (kind, where, status + (": " + cmd[:90] if status == "ran" else "")), flush=True)
    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        return 1
    print("%d commands: %s" % (len(ran), ", ".join("%d %s" % (n, s) for s, n in sorted(counts.items()))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
