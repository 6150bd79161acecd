# Shell helpers of the ROS shell tests (sourced): a roscore of the test's own, and a folder's
# exact state.

# private_roscore BASE: a roscore on a port in BASE..BASE+299 with its files in $work (the
# caller's temporary folder), ROS_MASTER_URI and ROS_HOME set to it; on exit it is stopped and
# $work removed. Returns once the master answers.
private_roscore() {
  local port=$(($1 + RANDOM % 300))
  export ROS_MASTER_URI=http://localhost:$port ROS_HOME=$work/ros_home
  roscore -p "$port" >"$work/roscore.log" 2>&1 &
  core=$!
  trap 'kill $core 2>/dev/null; wait $core 2>/dev/null; rm -rf "$work"' EXIT
  for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
}

# folder_state DIR: every entry's type, path and link target, and every file's md5: equal
# before and after a command exactly when it left the folder as it was.
folder_state() { (cd "$1" && find . -printf '%y %p %l\n' | sort && find . -type f -print0 | sort -z | xargs -0 md5sum); }
