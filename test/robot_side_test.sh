#!/usr/bin/env bash
# The robot side without libtorch.
#   robot_side_test.sh needed FILE...   no NEEDED entry of these libraries and programs names
#                                       libtorch or its parts (libtorch*, libc10*)
#   robot_side_test.sh build SOURCE     configures and builds SOURCE robot-only (-O0) in a scratch folder
#                                       (CMake never looks for Torch: its cache holds no Torch_DIR),
#                                       checks that nothing of the learning layers was built, then
#                                       runs that build's tests. As root it does so with libtorch
#                                       hidden: in a mount namespace of its own, the files of the
#                                       installed libtorch packages (headers, CMake files, libraries)
#                                       are empty, as on a robot's computer without libtorch.
set -euo pipefail
mode=$1
shift
case "$mode" in
  needed)
    bad=0
    for file in "$@"; do
      needed=$(readelf -d "$file" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
      [ -n "$needed" ] || { echo "FAIL: $file has no NEEDED entries (not a dynamic ELF file?)"; exit 1; }
      torch=$(echo "$needed" | grep -E '^lib(torch|c10)' || true)
      if [ -n "$torch" ]; then
        echo "FAIL: $(basename "$file") needs $(echo $torch)"
        bad=1
      else
        echo "ok: $(basename "$file") ($(echo "$needed" | wc -l) NEEDED entries, none of libtorch)"
      fi
    done
    exit $bad
    ;;
  build)
    source=$1
    if [ "${ROBOT_SIDE_TEST_TORCH_HIDDEN:-}" != 1 ] && [ "$(id -u)" -eq 0 ] &&
       unshare --mount --propagation private true 2>/dev/null; then
      exec unshare --mount --propagation private env ROBOT_SIDE_TEST_TORCH_HIDDEN=1 "$0" build "$source"
    fi
    if [ "${ROBOT_SIDE_TEST_TORCH_HIDDEN:-}" = 1 ]; then
      empty=$(mktemp -d)
      packages=$(dpkg-query -W -f='${binary:Package} ${db:Status-Abbrev}\n' 'libtorch*' | awk '$2 == "ii" {print $1}')
      hidden=0
      for path in $(dpkg -L $packages | grep -E '^/usr/include/[^/]+$|/cmake/[^/]+$|\.so(\.[0-9.]+)?$'); do
        [ -e "$path" ] || continue  # a link to nothing
        if [ -d "$path" ]; then mount --bind "$empty" "$path"; else mount --bind /dev/null "$path"; fi
        hidden=$((hidden + 1))
      done
      # the proof that it is hidden: libtorch's header no longer compiles, its library is empty
      if echo '#include <torch/torch.h>' | g++ -x c++ -fsyntax-only - 2>/dev/null ||
         [ -s "$(dpkg -L $packages | grep -m1 'libtorch_cpu\.so\.')" ]; then
        echo "FAIL: libtorch is still there after hiding $hidden paths"
        exit 1
      fi
      echo "libtorch hidden: $hidden paths of $(echo $packages) empty in this test's mount namespace"
    else
      echo "libtorch installed and not hidden (hiding it needs root): CMake is told not to look for it"
    fi
    scratch=$(mktemp -d /tmp/pomdp_rl_robot_only_XXXXXX)
    trap 'rm -rf "$scratch"' EXIT
    export PATH=/usr/bin:$PATH
    # Unoptimised (-O0, asserts on): what it shows is that the robot side configures, compiles,
    # links and passes its tests without libtorch, at a fraction of an optimised build's time.
    "$source/scripts/build" --robot-only --build-dir "$scratch/build" -DCMAKE_CXX_FLAGS_RELEASE=-O0
    # nothing of the learning layers was configured or built
    if ls "$scratch/build/devel/lib" | grep -E 'pomdp_rl_(learning|agents|training|agent_nodelet)'; then
      echo "FAIL: the robot-only build built a learning layer"
      exit 1
    fi
    [ ! -e "$scratch/build/devel/lib/pomdp_rl/train" ] || { echo "FAIL: the robot-only build built train"; exit 1; }
    grep -q '^POMDP_RL_ROBOT_ONLY:BOOL=ON' "$scratch/build/CMakeCache.txt"
    if grep -E '^(Torch|Caffe2)_DIR' "$scratch/build/CMakeCache.txt"; then
      echo "FAIL: the robot-only build looked for libtorch"
      exit 1
    fi
    set +u
    source "$scratch/build/devel/setup.bash"
    set -u
    cd "$scratch/build"
    ctest --output-on-failure
    ;;
  *)
    echo "usage: robot_side_test.sh needed FILE... | build SOURCE" >&2
    exit 2
    ;;
esac
