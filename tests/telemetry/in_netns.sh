#!/bin/sh
# Runs a command in a fresh network namespace with loopback up, so that tests never depend on
# (or touch) the machine's routes: `in_netns.sh route CMD...` adds the multicast route on
# loopback that LCM's udpm:// needs; `in_netns.sh noroute CMD...` leaves it out.
# Exit 77 (ctest: skipped) where no namespace can be made (neither root nor user namespaces).
mode=$1
shift
if [ "$mode" = route ]; then
  setup='ip link set lo up && ip route add 224.0.0.0/4 dev lo'
else
  setup='ip link set lo up'
fi
for u in "unshare -n" "unshare -rn"; do
  if $u true 2>/dev/null; then
    exec $u sh -c "$setup && exec \"\$@\"" sh "$@"
  fi
done
echo "in_netns.sh: cannot create a network namespace (needs root or user namespaces): skipped" >&2
exit 77
