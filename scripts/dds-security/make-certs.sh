#!/usr/bin/env bash
# DDS Security for one rig (issue 12; daemon/dds/README.md "Security"): two certificate
# authorities made with OpenSSL, and one folder per participant with everything Cyclone's
# builtin plugins read:
#   OUT/ca/identity_ca.{pem,key}, OUT/ca/permissions_ca.{pem,key}   (keep the keys off the backpack)
#   OUT/<role>/identity_ca.pem permissions_ca.pem governance.p7s     the CAs' certificates, the rules
#   OUT/<role>/cert.pem key.pem permissions.p7s                      the participant's own
# for the roles daemon (armapd: publishes state, poses, previews and command results, reads
# commands), pad (the operator's pad: publishes commands, reads everything) and viewer (reads
# state, poses and previews; never commands, never sees results). The governance (signed by the
# permissions CA) protects the domain: no unauthenticated participant joins; commands and results
# encrypted and access-controlled; state, poses and previews signed and access-controlled.
#   scripts/dds-security/make-certs.sh OUT [--rig NAME] [--domain ID] [--days N] [--test-intruders]
# --test-intruders adds the participants the tests try and the daemon must refuse: OUT/foreign_pad
# (a pad certificate from another identity CA) and OUT/expired_pad (the right CA, expired).
set -euo pipefail
usage() { echo "usage: $0 OUT [--rig NAME] [--domain ID] [--days N] [--test-intruders]" >&2; exit 2; }
[ $# -ge 1 ] || usage
out=$1; shift
rig=backpack-01 domain=0 days=3650 intruders=0
while [ $# -gt 0 ]; do
  case $1 in
    --rig) rig=${2:?}; shift 2 ;;
    --domain) domain=${2:?}; shift 2 ;;
    --days) days=${2:?}; shift 2 ;;
    --test-intruders) intruders=1; shift ;;
    *) usage ;;
  esac
done
case $domain in ''|*[!0-9]*) echo "$0: --domain $domain: expected a DDS domain id 0..230" >&2; exit 2 ;; esac
[ "$domain" -le 230 ] || { echo "$0: --domain $domain: expected a DDS domain id 0..230" >&2; exit 2; }
command -v openssl > /dev/null || { echo "$0: openssl is not installed (scripts/install-deps.sh)" >&2; exit 1; }
mkdir -p "$out/ca"
ca=$out/ca
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The permissions' validity and the certificates' (UTC, as DDS Security's XML wants it).
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

make_ca() {  # name subject
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -days "$days" \
    -subj "$2" -keyout "$ca/$1.key" -out "$ca/$1.pem" 2> /dev/null
}
# subject of a certificate as DDS Security's permissions name it (RFC 2253: CN first)
subject_of() { openssl x509 -noout -subject -nameopt RFC2253 -in "$1" | sed 's/^subject=//'; }

# A participant's key and certificate signed by an identity CA (its pem and key given).
make_identity() {  # dir subject ca_pem ca_key [startdate enddate]
  mkdir -p "$1"
  openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -subj "$2" \
    -keyout "$1/key.pem" -out "$tmp/req.csr" 2> /dev/null
  if [ $# -ge 6 ]; then
    # An explicit validity window (the expired intruder): `openssl ca` is the one that takes dates.
    mkdir -p "$tmp/ca-db"
    : > "$tmp/ca-db/index.txt"
    echo 01 > "$tmp/ca-db/serial"
    cat > "$tmp/ca.cnf" <<CNF
[ca]
default_ca = local
[local]
database = $tmp/ca-db/index.txt
serial = $tmp/ca-db/serial
new_certs_dir = $tmp/ca-db
default_md = sha256
policy = any
[any]
commonName = supplied
organizationName = optional
CNF
    openssl ca -batch -config "$tmp/ca.cnf" -cert "$3" -keyfile "$4" -in "$tmp/req.csr" -out "$1/cert.pem" \
      -startdate "$5" -enddate "$6" -notext 2> /dev/null
  else
    openssl x509 -req -sha256 -days "$days" -in "$tmp/req.csr" -CA "$3" -CAkey "$4" -CAcreateserial \
      -CAserial "$tmp/serial" -out "$1/cert.pem" 2> /dev/null
  fi
}

# One grant of the permissions document: what the subject may publish and subscribe.
grant() {  # name subject publish_topics subscribe_topics
  local pub="" sub="" t
  for t in $3; do pub+="<topic>$t</topic>"; done
  for t in $4; do sub+="<topic>$t</topic>"; done
  cat <<XML
    <grant name="$1">
      <subject_name>$2</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id>$domain</id></domains>
XML
  [ -n "$pub" ] && echo "        <publish><topics>$pub</topics></publish>"
  [ -n "$sub" ] && echo "        <subscribe><topics>$sub</topics></subscribe>"
  cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
XML
}

sign() {  # in.xml out.p7s
  openssl smime -sign -in "$1" -text -out "$2" -signer "$ca/permissions_ca.pem" -inkey "$ca/permissions_ca.key" \
    2> /dev/null
}

make_ca identity_ca "/CN=armap identity CA $rig/O=armap"
make_ca permissions_ca "/CN=armap permissions CA $rig/O=armap"

# One topic rule of the governance: access-controlled both ways, data and metadata protected so.
topic_rule() {  # expression protection_kind
  cat <<XML
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
XML
}

# Commands and their results: only who may, encrypted. State, poses, previews: signed, readable
# by the roles granted them.
cat > "$tmp/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id>$domain</id></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
$(topic_rule 'armap/command*' ENCRYPT)
$(topic_rule '*' SIGN)
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign "$tmp/governance.xml" "$ca/governance.p7s"

state_topics="armap/state armap/pose armap/map_preview"
declare -A subject
make_role() {  # role cn (what the role may publish and read is its grant's, below)
  make_identity "$out/$1" "/CN=$2/O=armap" "$ca/identity_ca.pem" "$ca/identity_ca.key"
  subject[$1]=$(subject_of "$out/$1/cert.pem")
}
make_role daemon "armapd $rig"
make_role pad "armap-pad $rig"
make_role viewer "armap-viewer $rig"

{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
  echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
  echo '  <permissions>'
  grant daemon "${subject[daemon]}" "$state_topics armap/command_result" "armap/command"
  grant pad "${subject[pad]}" "armap/command" "$state_topics armap/command_result"
  grant viewer "${subject[viewer]}" "" "$state_topics"
  echo '  </permissions>'
  echo '</dds>'
} > "$tmp/permissions.xml"
sign "$tmp/permissions.xml" "$ca/permissions.p7s"

install_shared() {  # dir
  cp "$ca/identity_ca.pem" "$ca/permissions_ca.pem" "$ca/governance.p7s" "$1/"
  cp "$ca/permissions.p7s" "$1/permissions.p7s"
  chmod 600 "$1/key.pem"
}
for role in daemon pad viewer; do install_shared "$out/$role"; done

if [ "$intruders" = 1 ]; then
  # Another CA's pad: the same subject as the real pad, so only the CA tells them apart.
  mkdir -p "$tmp/foreign"
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -days "$days" \
    -subj "/CN=armap identity CA $rig/O=armap" -keyout "$tmp/foreign/ca.key" -out "$tmp/foreign/ca.pem" 2> /dev/null
  make_identity "$out/foreign_pad" "/CN=armap-pad $rig/O=armap" "$tmp/foreign/ca.pem" "$tmp/foreign/ca.key"
  install_shared "$out/foreign_pad"
  cp "$tmp/foreign/ca.pem" "$out/foreign_pad/identity_ca.pem"  # it trusts its own CA: it gets as far as the handshake
  # The right CA, but its validity ended a year ago.
  make_identity "$out/expired_pad" "/CN=armap-pad $rig/O=armap" "$ca/identity_ca.pem" "$ca/identity_ca.key" \
    "$(date -u -d '-2 years' +%Y%m%d%H%M%SZ)" "$(date -u -d '-1 year' +%Y%m%d%H%M%SZ)"
  install_shared "$out/expired_pad"
fi
echo "DDS Security for rig $rig, domain $domain: $out/{daemon,pad,viewer}$([ "$intruders" = 1 ] && echo ", intruders foreign_pad, expired_pad")"
