#!/usr/bin/env bash
# make_security.sh DIR [--days N] [--odometry 'TOPICS']: a test CA, the DDS Security governance and, per identity, a
# certificate, a private key and the permissions, all signed by the CA (openssl only).
#
#   DIR/ca.cert.pem  ca.key.pem          the CA (identity CA and permissions CA)
#   DIR/governance.xml  governance.p7s   every topic access-controlled and encrypted
#   DIR/<identity>/cert.pem key.pem      identity: bridge calibrator localizer operator monitor
#   DIR/<identity>/permissions.xml permissions.p7s
#
# Idempotent: keys and certificates are made only when missing; the XML documents are rewritten,
# and re-signed only when their text changed. Point a deployment's `security: {keys: DIR}` at it.
# The CA's key stays in DIR: fine for tests; for a site, move ca.key.pem off the robots.
set -euo pipefail

usage() { echo "usage: $0 DIR [--days N] [--odometry 'rt/robot1/odom ...']" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
DIR=$1; shift
DAYS=3650
# Wire names of the robots' nav_msgs/Odometry topics the calibrator may read (anchors[].odometry_topic
# /robot1/odom is rt/robot1/odom on the wire); fnmatch patterns.
ODOMETRY='rt/*odom*'
while [[ $# -gt 0 ]]; do
  case $1 in
    --days) [[ $# -ge 2 && $2 =~ ^[0-9]+$ ]] || usage; DAYS=$2; shift 2 ;;
    --odometry) [[ $# -ge 2 ]] || usage; ODOMETRY=$2; shift 2 ;;
    *) usage ;;
  esac
done
command -v openssl >/dev/null || { echo "$0: openssl not found (apt-get install openssl)" >&2; exit 1; }
mkdir -p "$DIR"
DIR=$(cd "$DIR" && pwd)
umask 077

# Domains the documents cover (DDS domain ids 0..232, the range ROS_DOMAIN_ID allows).
DOMAINS='<domains><id_range><min>0</min><max>232</max></id_range></domains>'
# Validity of the permissions: from a day ago (clock skew) for DAYS days.
NOT_BEFORE=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
NOT_AFTER=$(date -u -d "+${DAYS} days" +%Y-%m-%dT%H:%M:%S)

# ECDSA P-256: one of the two key types Fast DDS's PKI-DH accepts (the other is RSA-2048).
new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1" 2>/dev/null; }

if [[ ! -s $DIR/ca.cert.pem || ! -s $DIR/ca.key.pem ]]; then
  new_key "$DIR/ca.key.pem"
  openssl req -x509 -new -key "$DIR/ca.key.pem" -sha256 -days "$DAYS" -subj "/O=uwb-autocal/CN=uwb-autocal test CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$DIR/ca.cert.pem"
  # A new CA invalidates everything it signed before.
  rm -f "$DIR"/*/cert.pem "$DIR"/*.p7s "$DIR"/*/permissions.p7s
fi

# Writes $2 to $1 when the text differs; returns 0 when the file changed.
write_if_changed() {
  if [[ -f $1 ]] && [[ "$(cat "$1")" == "$2" ]]; then return 1; fi
  printf '%s\n' "$2" > "$1"
}

# Signs $1 (XML) into $2 (S/MIME, text mode, as Fast DDS reads it) when missing or stale.
sign() {
  if [[ $3 == changed || ! -s $2 ]]; then
    openssl smime -sign -text -in "$1" -out "$2" -signer "$DIR/ca.cert.pem" -inkey "$DIR/ca.key.pem"
  fi
}

GOVERNANCE=$(cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $DOMAINS
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <!-- Every topic (rt/uwb/* and the robots' odometry alike): only what a participant's
               permissions grant, data and metadata encrypted. -->
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
)
state=same
write_if_changed "$DIR/governance.xml" "$GOVERNANCE" && state=changed
sign "$DIR/governance.xml" "$DIR/governance.p7s" "$state"

# <publish>/<subscribe> ($1) of a space-separated list of wire topic names (fnmatch patterns);
# nothing for an empty list.
criteria() {
  [[ -n $2 ]] || return 0
  local t out="<$1><topics>" list
  read -ra list <<<"$2"  # split on blanks without expanding the patterns as file names
  for t in "${list[@]}"; do out+="<topic>$t</topic>"; done
  echo "$out</topics></$1>"
}

RANGES=rt/uwb/ranges
COMMAND=rt/uwb/calibration/command
STATUS=rt/uwb/calibration/status
ANCHORS='rt/uwb/anchors rt/uwb/anchors/*'
TAGS='rt/uwb/tags rt/uwb/tags/*'
DIAGNOSTICS=rt/diagnostics
# tf2's frames: the calibrator's anchors, the localizer's tags (their markers are under rt/uwb/anchors/*).
TF=rt/tf
# Sharded localizers (localizer.shards > 1) say to each other that they are there.
SHARDS=rt/uwb/localizer/shards

# identity  publish  subscribe
identity() {
  local name=$1 publish=$2 subscribe=$3 sub
  mkdir -p "$DIR/$name"
  if [[ ! -s $DIR/$name/key.pem ]]; then new_key "$DIR/$name/key.pem"; rm -f "$DIR/$name/cert.pem"; fi
  if [[ ! -s $DIR/$name/cert.pem ]]; then
    openssl req -new -key "$DIR/$name/key.pem" -subj "/O=uwb-autocal/CN=$name" -out "$DIR/$name/cert.csr"
    printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$DIR/$name/ext.cnf"
    openssl x509 -req -in "$DIR/$name/cert.csr" -CA "$DIR/ca.cert.pem" -CAkey "$DIR/ca.key.pem" \
      -CAcreateserial -sha256 -days "$DAYS" -extfile "$DIR/$name/ext.cnf" -out "$DIR/$name/cert.pem" 2>/dev/null
    rm -f "$DIR/$name/cert.csr" "$DIR/$name/ext.cnf"
  fi
  # The subject exactly as the certificate carries it (RFC 2253, as Fast DDS compares it).
  sub=$(openssl x509 -in "$DIR/$name/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  local doc
  doc=$(cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="uwb_$name">
      <subject_name>$sub</subject_name>
      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>
      <allow_rule>
        $DOMAINS
        $(criteria publish "$publish")
        $(criteria subscribe "$subscribe")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
)
  # The validity dates change every run: compare the document without them.
  local old=""
  [[ -f $DIR/$name/permissions.xml ]] && old=$(sed 's|<validity>.*</validity>||' "$DIR/$name/permissions.xml")
  if [[ $old != "$(sed 's|<validity>.*</validity>||' <<<"$doc")" || ! -s $DIR/$name/permissions.p7s ]]; then
    printf '%s\n' "$doc" > "$DIR/$name/permissions.xml"
    sign "$DIR/$name/permissions.xml" "$DIR/$name/permissions.p7s" changed
  fi
}

# The bridge publishes ranges and its devices' health, and executes START/ABORT.
identity bridge "$RANGES $DIAGNOSTICS" "$COMMAND"
# The calibrator reads ranges, commands, the robots' odometry and the bridges' health (the cause of
# a round that never came); publishes maps (and the propagated map, the RViz markers), status, its own
# periodic START, its health and the anchors' frames on /tf.
identity calibrator "$STATUS $ANCHORS $COMMAND $DIAGNOSTICS $TF" "$RANGES $COMMAND $ODOMETRY $DIAGNOSTICS"
# The localizer reads maps and tag ranges, publishes fixes, the per-tag pose topics, its health and the
# tags' frames; sharded, its presence to the other shards.
identity localizer "$TAGS $DIAGNOSTICS $TF $SHARDS" "$ANCHORS $RANGES $SHARDS"
# The operator (uwb_ctl) sends commands and may watch every topic (uwb_ctl echo ...).
identity operator "$COMMAND" "rt/uwb/* $DIAGNOSTICS $TF"
# uwb_launch's demo monitor only watches maps, fixes, status and commands.
identity monitor "" "$ANCHORS $TAGS $STATUS $COMMAND"

rm -f "$DIR/ca.cert.srl"
echo "$0: DDS Security files in $DIR"
