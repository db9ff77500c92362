#!/bin/bash
# onb on another device: runs $ONB_REAL with `--device $ONB_DEVICE` added to
# every subcommand that takes one, unless the command names a device (or
# asks for help) itself. The command-line tests take it in place of onb for
# their swiftshader: reruns (tests/CMakeLists.txt). exec keeps the process,
# so signals reach onb itself.
set -u
case "${1:-}" in
frames | check | accuracy | disc | seams | bad-inputs | bench | pack | unpack | pack-accuracy | render) ;;
*) exec "$ONB_REAL" "$@" ;;
esac
for a in "$@"; do
    case "$a" in --device | --device=* | --help | -h) exec "$ONB_REAL" "$@" ;; esac
done
exec "$ONB_REAL" "$@" --device "$ONB_DEVICE"
