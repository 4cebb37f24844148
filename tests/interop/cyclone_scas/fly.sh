#!/bin/sh
# fly.sh CAMPAIGN DB SCAS-COMMAND...: start rig-plant on the campaign's domain (230 unless
# $DOMAIN), the given SCAS command, fly CAMPAIGN with clearance run into DB, stop both.
# Example: ./fly.sh attach-campaign.yaml /tmp/cyc.db /tmp/cyc-build/cyclone-scas --domain 230
set -u
campaign=$1; db=$2; shift 2
domain=${DOMAIN:-230}
main=${CLEARRIG_MAIN:-/work/main}
export FASTRTPS_DEFAULT_PROFILES_FILE="$main/deploy/dds/profiles.xml"
log=${LOGDIR:-/tmp}/fly-$(basename "$db" .db)
rm -f "$db"
"$main/build/rig/rig-plant" --domain "$domain" >"$log-plant.log" 2>&1 & plant=$!
"$@" >"$log-scas.log" 2>&1 & scas=$!
sleep 1
timeout 600 "$main/build/clearance/cli/clearance" run "$campaign" --db "$db" --domain "$domain" >"$log-run.log" 2>&1
rc=$?
pkill -TERM -P "$scas" 2>/dev/null  # a wrapper (strace): its child too
kill -TERM "$scas" "$plant" 2>/dev/null
wait "$scas" "$plant" 2>/dev/null
echo "clearance run exit $rc (logs $log-*.log)"
exit $rc
