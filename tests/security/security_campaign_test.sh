#!/usr/bin/env bash
# DDS-Security on whole rigs (issue 17, docs/lab.md "Secure lab"), loopback:
#   1. the demo's hil stages (deploy/campaigns/qtw-demo.yaml) flown on a secure local rig
#      (`clearance run --security DIR`) store verdicts and margins bit-identical to the plain rig,
#      and every node logs that it runs secure;
#   2. a participant without a certificate (`clearance self-check --peers` without --security)
#      on the domain of a secure attached rig discovers the participants (SPDP is plain by the
#      DDS-Security design) but not one of their endpoints; with the monitor identity it lists
#      the plant and the SCAS with every endpoint matching;
#   3. a node whose directory lacks a file refuses to start (exit 1) naming the file; a missing
#      directory is bad input (exit 2) naming --security;
#   4. `clearance serve` over TLS (--tls-cert/--tls-key): HTTPS answers with the token (200) and
#      refuses without it (401), plain HTTP gets no answer on that port, no copy of the key is
#      left in /tmp; off loopback without TLS (and without --insecure) it refuses to start
#      (exit 2) before binding anything.
#   tests/security/security_campaign_test.sh CLEARANCE RIG_PLANT RIG_SCAS SOURCE_DIR WORK_DIR
set -euo pipefail
CLEARANCE="$1"; PLANT="$2"; SCAS="$3"; SRC="$4"; WORK="$5"
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "SKIPPED: sqlite3 is not installed"; exit 77; }
command -v openssl >/dev/null || { echo "SKIPPED: openssl is not installed"; exit 77; }
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/dds/profiles.xml"
unset CLEARRIG_SECURITY_DIR
rm -rf "$WORK"; mkdir -p "$WORK"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
bash "$SRC/deploy/security/make-pki.sh" "$WORK/pki" > /dev/null
verdicts() { sqlite3 "$1" "SELECT s.name, r.point_index, r.verdict, printf('%.17g', r.margin), printf('%.17g', r.model_margin), hex(r.verdicts) FROM hil_runs r JOIN stages s ON s.id = r.stage_id ORDER BY s.name, r.point_index"; }

# 1. the demo campaign (deploy/campaigns/qtw-demo.yaml: its hil stages hil_worst and
#    hil_transition, 6 points, pitch steps, doublets, sweeps) on a plain and on a secure local rig
cp "$SRC/deploy/campaigns/qtw-demo.yaml" "$WORK/demo.yaml"
"$CLEARANCE" run "$WORK/demo.yaml" --db "$WORK/plain.db" --quiet -j 2 > "$WORK/plain.log" 2>&1 || { tail "$WORK/plain.log"; fail "plain run"; }
"$CLEARANCE" run "$WORK/demo.yaml" --db "$WORK/secure.db" --quiet -j 2 --security "$WORK/pki" > "$WORK/secure.log" 2>&1 ||
  { tail -20 "$WORK/secure.log"; fail "secure run"; }
verdicts "$WORK/plain.db" > "$WORK/plain.txt"
verdicts "$WORK/secure.db" > "$WORK/secure.txt"
n="$(wc -l < "$WORK/plain.txt")"
[ "$n" -ge 6 ] || fail "the plain run stored $n hil points, expected the demo's 6"
grep -q rig_fault "$WORK/plain.txt" && fail "the plain run has a rig fault"
diff "$WORK/plain.txt" "$WORK/secure.txt" || fail "the secure rig's verdicts differ from the plain rig's"
for who in "rig-plant: DDS-Security on" "rig-scas: DDS-Security on" "DDS-Security role driver"; do
  grep -q "$who" "$WORK/secure.log" || fail "no '$who' in the secure run's log"
done
echo "verdicts: the demo's $n hil points on the secure rig are bit-identical to the plain rig"
cut -d'|' -f1-5 "$WORK/secure.txt"
# The campaign of the cases below: the demo's transition points alone.
sed -e "s/RIG_MODE/local/" -e '/RIG_DOMAIN/d' "$SRC/tests/lab/lab_transition.yaml.in" > "$WORK/c.yaml"
# A campaign that requires security refuses a plain rig (exit 2, the line of the setting),
# before its database is opened, and flies with --security.
sed -e 's/^rig:$/rig:\n  security: required/' "$WORK/c.yaml" > "$WORK/req.yaml"
grep -q "security: required" "$WORK/req.yaml" || fail "test setup: no rig: line in the campaign"
line="$(grep -n "security: required" "$WORK/req.yaml" | cut -d: -f1)"
rc=0; "$CLEARANCE" run "$WORK/req.yaml" --db "$WORK/req.db" --quiet > "$WORK/req.log" 2>&1 || rc=$?
[ "$rc" = 2 ] || { cat "$WORK/req.log"; fail "security: required without --security exited $rc, expected 2"; }
grep -q "req.yaml:$line.*security: required, but no DDS-Security directory" "$WORK/req.log" || { cat "$WORK/req.log"; fail "the error does not name the file, line and setting"; }
[ ! -e "$WORK/req.db" ] || fail "the refused run created its database"
"$CLEARANCE" run "$WORK/req.yaml" --db "$WORK/req.db" --quiet --security "$WORK/pki" > "$WORK/req2.log" 2>&1 || { tail "$WORK/req2.log"; fail "security: required with --security"; }
echo "required: refused without --security (exit 2 at req.yaml:$line), flown with it"

# 2. a secure attached rig, listened to with and without an identity
DOMAIN=$(( $$ % 90 + 100 ))
"$PLANT" --domain "$DOMAIN" --security "$WORK/pki" --idle-exit-s 60 > "$WORK/plant.log" 2>&1 & PIDS+=($!)
"$SCAS" --domain "$DOMAIN" --security "$WORK/pki" --idle-exit-s 60 > "$WORK/scas.log" 2>&1 & PIDS+=($!)
"$CLEARANCE" self-check --peers --domain "$DOMAIN" --wait 4 --json > "$WORK/rogue.json" 2> "$WORK/rogue.err" ||
  { cat "$WORK/rogue.err"; fail "self-check --peers without an identity"; }
n_part="$({ grep -o '"guid_prefix"' "$WORK/rogue.json" || true; } | wc -l)"
n_ep="$({ grep -o '"topic"' "$WORK/rogue.json" || true; } | wc -l)"
[ "$n_ep" = 0 ] || { cat "$WORK/rogue.json"; fail "a participant without a certificate discovered $n_ep rig endpoints"; }
"$CLEARANCE" self-check --peers --domain "$DOMAIN" --wait 4 --security "$WORK/pki" --expect plant,scas > "$WORK/monitor.txt" 2>&1 ||
  { cat "$WORK/monitor.txt"; fail "self-check --peers with the monitor identity"; }
grep -q "0 endpoint mismatch" "$WORK/monitor.txt" || fail "mismatches seen by the monitor"
echo "rogue: $n_part participants seen without a certificate, 0 endpoints; the monitor identity lists plant and SCAS, all endpoints matching"

# 3. missing files
rm "$WORK/pki/permissions-scas.smime"
rc=0; "$SCAS" --domain "$DOMAIN" --security "$WORK/pki" > "$WORK/missing.log" 2>&1 || rc=$?
[ "$rc" = 1 ] || fail "rig-scas without its permissions file exited $rc, expected 1"
grep -q "$WORK/pki/permissions-scas.smime" "$WORK/missing.log" || { cat "$WORK/missing.log"; fail "the missing file is not named"; }
rc=0; "$SCAS" --domain "$DOMAIN" --security "$WORK/no-such-dir" > "$WORK/nodir.log" 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "rig-scas --security with a missing directory exited $rc, expected 2"
grep -q -- "--security: '$WORK/no-such-dir' is not a directory" "$WORK/nodir.log" || { cat "$WORK/nodir.log"; fail "--security not named"; }
echo "missing: a node without its permissions file exits 1 naming it; a missing directory exits 2 naming --security"

# 4. HTTPS
command -v curl >/dev/null || { echo "SKIPPED (part 4): curl is not installed"; echo PASS; exit 0; }
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout "$WORK/tls.key" -out "$WORK/tls.pem" \
  -days 2 -subj "/CN=127.0.0.1" -addext "subjectAltName=IP:127.0.0.1" 2>/dev/null
before="$({ ls /tmp/clearrig-tls-* 2>/dev/null || true; } | wc -l)"
"$CLEARANCE" serve --db "$WORK/req.db" --listen 127.0.0.1:0 --token "tok-$$-secret" --tls-cert "$WORK/tls.pem" \
  --tls-key "$WORK/tls.key" > "$WORK/serve.log" 2>&1 & PIDS+=($!)
for i in $(seq 50); do grep -q "serving https://" "$WORK/serve.log" && break; sleep 0.1; done
url="$(grep -o 'https://127.0.0.1:[0-9]*/' "$WORK/serve.log")" || { cat "$WORK/serve.log"; fail "serve did not say it serves https"; }
code() { curl -s -m 5 -o /dev/null -w '%{http_code}' "$@" || true; }
[ "$(code --cacert "$WORK/tls.pem" -H "Authorization: Bearer tok-$$-secret" "${url}api/v1/campaigns")" = 200 ] || fail "HTTPS with the token"
[ "$(code --cacert "$WORK/tls.pem" "${url}api/v1/campaigns")" = 401 ] || fail "HTTPS without the token was not refused with 401"
[ "$(code "http://${url#https://}api/v1/campaigns")" = 000 ] || fail "plain HTTP got an answer on the TLS port"
curl -s -m 5 --cacert "$WORK/tls.pem" -H "Authorization: Bearer tok-$$-secret" "${url}api/v1/campaigns" | grep -q '"lab-transition"' ||
  fail "HTTPS: the campaign is not listed"
[ "$({ ls /tmp/clearrig-tls-* 2>/dev/null || true; } | wc -l)" = "$before" ] || fail "a copy of the TLS key was left in /tmp"
rc=0; "$CLEARANCE" serve --db "$WORK/secure.db" --listen 10.255.255.1:8080 --token "tok-$$-secret" > "$WORK/offlo.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "requires TLS" "$WORK/offlo.log" || { cat "$WORK/offlo.log"; fail "off loopback without TLS: exit $rc"; }
echo "tls: HTTPS 200 with the token, 401 without, no answer to plain HTTP; off loopback without TLS refused (exit 2)"
echo PASS
