#!/usr/bin/env bash
# A test public-key infrastructure for a DDS-Security rig (docs/lab.md "Secure lab"):
#   deploy/security/make-pki.sh DIR [--days N] [--expired ROLE]
# writes into DIR (created; existing files are replaced):
#   ca.key, ca.pem                    the certificate authority (ECDSA P-256, self-signed), used
#                                     both as identity CA and as permissions CA
#   ROLE.key, ROLE.pem                one identity per node role (CN=clearrig-ROLE), signed by the CA
#   governance.xml, governance.smime  domains 0-232: authenticated participants only, join access
#                                     control, discovery, liveliness and every RTPS message
#                                     authenticated (signed: AES-GMAC), every clearrig/ topic
#                                     read/write access controlled, its data encrypted (AES-GCM)
#                                     and its submessages signed
#   permissions-ROLE.xml, .smime      what ROLE may publish and subscribe (docs/icd.md), default deny
# Roles: plant, scas, driver (the campaign runner), selfcheck (`clearance self-check`), monitor
# (`clearance self-check --peers`: joins, reads status only). Validity: from now for N days
# (default 365). --expired ROLE makes that role's certificate and grant valid 2020-01-01 to
# 2020-01-02 only (for the test that an expired identity is refused).
# A real lab replaces ca.* by its own CA and issues the identities from it (docs/lab.md).
set -euo pipefail
die() { echo "make-pki: $*" >&2; exit 2; }
[ $# -ge 1 ] || die "usage: make-pki.sh DIR [--days N] [--expired ROLE]"
DIR="$1"; shift
DAYS=365; EXPIRED=""
while [ $# -gt 0 ]; do
  case "$1" in
    --days) [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]{0,4}$ ]] || die "--days: a whole number of days (1..99999)"; DAYS="$2"; shift 2 ;;
    --expired) [ $# -ge 2 ] || die "--expired: a role"; EXPIRED="$2"; shift 2 ;;
    *) die "unknown argument '$1'" ;;
  esac
done
command -v openssl >/dev/null || die "openssl is not installed (apt-get install openssl)"
ROLES=(plant scas driver selfcheck monitor)
[ -z "$EXPIRED" ] || printf '%s\n' "${ROLES[@]}" | grep -qx "$EXPIRED" || die "--expired: unknown role '$EXPIRED' (${ROLES[*]})"
mkdir -p "$DIR"
DIR="$(cd "$DIR" && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

# openssl ca keeps a small database; it lives in WORK and is thrown away.
touch "$WORK/index.txt"; echo 1000 > "$WORK/serial"
cat > "$WORK/ca.cnf" <<CNF
[ ca ]
default_ca = clearrig
[ clearrig ]
dir = $WORK
database = \$dir/index.txt
serial = \$dir/serial
new_certs_dir = \$dir
default_md = sha256
policy = any
unique_subject = no
copy_extensions = none
x509_extensions = identity
[ any ]
commonName = supplied
[ identity ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
CN = clearrig-ca
[ ca_ext ]
basicConstraints = critical, CA:true
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
CNF

openssl ecparam -name prime256v1 -genkey -noout -out "$DIR/ca.key" 2>/dev/null
openssl req -config "$WORK/ca.cnf" -x509 -new -key "$DIR/ca.key" -days "$DAYS" -sha256 \
  -extensions ca_ext -out "$DIR/ca.pem" 2>/dev/null
chmod 600 "$DIR/ca.key"

stamp() { date -u -d "$1" +%Y%m%d%H%M%SZ; }      # openssl ca dates
iso() { date -u -d "$1" +%Y-%m-%dT%H:%M:%S; }     # permissions validity
NOW="$(date -u +%Y-%m-%dT%H:%M:%S)"
for role in "${ROLES[@]}"; do
  openssl ecparam -name prime256v1 -genkey -noout -out "$DIR/$role.key" 2>/dev/null
  chmod 600 "$DIR/$role.key"
  openssl req -new -key "$DIR/$role.key" -subj "/CN=clearrig-$role" -out "$WORK/$role.csr" 2>/dev/null
  if [ "$role" = "$EXPIRED" ]; then
    from="2020-01-01T00:00:00"; to="2020-01-02T00:00:00"
  else
    from="$NOW"; to="$(date -u -d "$NOW $DAYS days" +%Y-%m-%dT%H:%M:%S)"
  fi
  openssl ca -config "$WORK/ca.cnf" -batch -notext -cert "$DIR/ca.pem" -keyfile "$DIR/ca.key" \
    -startdate "$(stamp "$from")" -enddate "$(stamp "$to")" -in "$WORK/$role.csr" -out "$DIR/$role.pem" 2>/dev/null
  printf '%s %s\n' "$(iso "$from")" "$(iso "$to")" > "$WORK/$role.validity"
done

cat > "$DIR/governance.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<!-- ClearRig rig governance (deploy/security/make-pki.sh): every participant authenticated;
     discovery, liveliness and every RTPS message signed (authenticated, not secret: what is
     secret is the topic data); every clearrig/ topic under read and write access control, its
     data encrypted and its submessages signed. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>SIGN</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>clearrig/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

block() {  # publish|subscribe TOPIC...: the rule's block, nothing when no topic
  local kind="$1" t; shift
  [ $# -gt 0 ] || return 0
  printf '        <%s>\n          <topics>\n' "$kind"
  for t in "$@"; do printf '            <topic>clearrig/%s</topic>\n' "$t"; done
  printf '          </topics>\n        </%s>' "$kind"
}
grant() {  # ROLE "PUBLISH TOPICS" "SUBSCRIBE TOPICS"
  local role="$1" from to
  read -r from to < "$WORK/$role.validity"
  cat > "$DIR/permissions-$role.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- ClearRig permissions of role $role (deploy/security/make-pki.sh; topics as in docs/icd.md). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="clearrig-$role">
      <subject_name>CN=clearrig-$role</subject_name>
      <validity><not_before>$from</not_before><not_after>$to</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$(block publish $2)
$(block subscribe $3)
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
}
grant plant "sensors pilot trace status" "config control actuators"
grant scas "actuators status" "config control sensors pilot"
grant driver "config control" "trace status"
grant selfcheck "selfcheck" "selfcheck"
grant monitor "" "status"

sign() { openssl smime -sign -in "$DIR/$1.xml" -text -out "$DIR/$1.smime" -signer "$DIR/ca.pem" -inkey "$DIR/ca.key" 2>/dev/null; }
sign governance
for role in "${ROLES[@]}"; do sign "permissions-$role"; done
echo "make-pki: CA, ${#ROLES[@]} identities (${ROLES[*]}), governance and permissions in $DIR${EXPIRED:+ ($EXPIRED expired)}"
