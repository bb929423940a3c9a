#!/usr/bin/env bash
# Installs the Debian packages the tests use when they are missing:
#   chromium + chromium-driver  (the viewer's browser tests)
#   libosmesa6                  (MuJoCo's offscreen rendering on the CPU, MUJOCO_GL=osmesa)
#   graphviz                    (frame-tree PNGs, tf view_frames style)
# Quiet when all are there; never fails the build: tests that need a missing one skip, saying why.
set -u
need=()
command -v chromium >/dev/null 2>&1 || need+=(chromium chromium-driver)
ldconfig -p 2>/dev/null | grep -q libOSMesa || need+=(libosmesa6)
command -v dot >/dev/null 2>&1 || need+=(graphviz)
[ ${#need[@]} -eq 0 ] && exit 0
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  echo "installing system packages for the tests: ${need[*]} (apt-get)…"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}") >/dev/null 2>&1 \
    || echo "warning: could not install ${need[*]}; the tests that need them will be skipped"
else
  echo "warning: missing ${need[*]} and cannot apt-get install them; the tests that need them will be skipped"
fi
exit 0
