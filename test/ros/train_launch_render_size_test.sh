#!/usr/bin/env bash
# train.launch renders the frame side the agent's config expects: the simulator's image_width
# (roslaunch --dump-params) equals env.render_size as prospec_train --check resolves it from
# the same config and profile (profile auto = the CPU pixel profile for pixels on a CPU, whose
# shift wants an 84 render; otherwise config/<task>.yaml's). A mismatch would stop the agent at
# its start ("the simulator renders 100x100 but config env.render_size is 84").
#   train_launch_render_size_test.sh <source dir> <prospec_train>   (in the package's environment)
set -euo pipefail
src="$1"
train="$2"
fails=0

# env.render_size of prospec_train's resolved config for a task, with a profile or none.
resolved() {
  local task="$1" profile="$2"
  local args=(--config "$src/config/$task.yaml" --check)
  [ -n "$profile" ] && args+=(--profile "$src/config/profiles/$profile.yaml")
  "$train" "${args[@]}" 2>/dev/null | awk '$1 == "render_size:" {print $2; exit}'
}

# The image_width values train.launch (or another launch file) gives its simulators.
launched() {
  local file="$1"
  shift
  roslaunch "$src/launch/$file" "$@" --dump-params 2>/dev/null |
    awk '/mujoco_sim\/image_width:/ {print $2}' | sort -u | tr '\n' ' ' | sed 's/ $//'
}

expect() {
  local what="$1" got="$2" want="$3"
  if [ -z "$want" ] || [ "$got" != "$want" ]; then
    echo "FAIL: $what: the simulators render '$got', the agent's config wants '$want'"
    fails=$((fails + 1))
  else
    echo "ok: $what: $got"
  fi
}

pixels_profile="$(resolved cartpole_swingup cpu_pixels)"
paper="$(resolved cartpole_swingup "")"
[ "$pixels_profile" != "$paper" ] || echo "note: the CPU pixel profile renders what the paper's config does ($paper)"
expect "cartpole pixels, device cpu, profile auto" \
  "$(launched train.launch task:=cartpole_swingup)" "$pixels_profile"
expect "cartpole pixels, profile paper" \
  "$(launched train.launch task:=cartpole_swingup profile:=paper)" "$paper"
expect "cartpole pixels, device cuda" \
  "$(launched train.launch task:=cartpole_swingup device:=cuda)" "$paper"
expect "cartpole state (frames for rviz only)" \
  "$(launched train.launch task:=cartpole_swingup obs:=state)" "$paper"
expect "cartpole pixels, two simulators" \
  "$(launched train.launch task:=cartpole_swingup sims:=2)" "$pixels_profile"
expect "train_walker.launch, its defaults" \
  "$(launched train_walker.launch)" "$(resolved walker_walk cpu_pixels)"
expect "render_size given" "$(launched train.launch task:=cartpole_swingup render_size:=96)" 96
[ "$fails" -eq 0 ] || { echo "$fails case(s) failed"; exit 1; }
echo "all cases passed"
