#!/usr/bin/env bash
# Every metric is named in one place: no source file outside src/store/metrics.cpp spells a metric's name as a
# string (each names it by its store::Metric), so a misspelt name cannot pass anywhere.
#   metric_names.sh GSO SOURCE_DIR     exit 0: none; 1: each place listed
set -euo pipefail
gso=$1 root=$2
status=0
for name in $("$gso" metrics | cut -f1); do
  hits=$(grep -rn --include='*.cpp' --include='*.h' "\"$name\"" "$root/src" "$root/render" "$root/python" |
         grep -v "^$root/src/store/metrics.cpp:" | grep -vE '^[^:]+:[0-9]+:\s*//' | grep -vE '//.*"'"$name"'"' || true)
  if [ -n "$hits" ]; then
    echo "metric '$name' spelt out of the metric table:"
    echo "${hits//$root\//}"
    status=1
  fi
done
[ $status -eq 0 ] && echo "metric names: each only in src/store/metrics.cpp"
exit $status
