#!/usr/bin/env bash
# Creates everything DDS Security needs for a heliflex deployment (deploy/README.md "Security"):
#   OUT/ca/ca.pem, ca.key              a certificate authority (identity and permissions CA)
#   OUT/governance.xml, governance.p7s  authenticated and encrypted discovery, encrypted data
#                                       (--protection), unauthenticated participants refused
#   OUT/<id>/cert.pem, key.pem          one identity per service and per monitor
#   OUT/<id>/permissions.xml, .p7s      exactly the topics the identity writes and reads
#
#   deploy/security/make-certs.sh [OUT] [--monitors N] [--days D] [--protection P] [--test-identities]
#
# OUT defaults to deploy/security/generated (git-ignored: keys are generated, never committed).
# --monitors N: identities monitor, monitor-2 ... monitor-N (read only; each monitor gets its own).
# --protection P: how every topic's samples are protected (deploy/README.md "Security"):
#   payload (default): each sample's data encrypted and authenticated (AES-GCM); the RTPS
#                      submessages around it (heartbeats, acknowledgements, gaps) unprotected
#   payload-sign: each sample's data authenticated (GMAC), not encrypted; submessages unprotected
#   encrypt: the data and every submessage encrypted and authenticated
#   sign: the data and every submessage authenticated, not encrypted
#   (measured cost on the main job: deploy/README.md "Security")
# Discovery and liveliness are encrypted, participants authenticated and access controlled in
# every profile.
# --test-identities: also identities the security tests use: 'observer' (valid, but may not write
# ControlInputs), 'expired' (certificate validity ended in 2020), 'tampered' (rotor's certificate
# with one byte of its signature changed) and 'stranger' (signed by another CA).
# Private keys are EC P-256, readable by the owner only. Hand each host only its own folder plus
# ca/ca.pem and governance.p7s (never ca/ca.key).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="$here/generated"
monitors=1
days=365
test_ids=0
protection=payload
while [ $# -gt 0 ]; do
  case "$1" in
    --monitors) monitors="$2"; shift 2 ;;
    --days) days="$2"; shift 2 ;;
    --test-identities) test_ids=1; shift ;;
    --protection) protection="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "make-certs.sh: unknown option '$1'" >&2; exit 2 ;;
    *) out="$1"; shift ;;
  esac
done
if ! [[ "$monitors" =~ ^[0-9]+$ ]] || [ "$monitors" -lt 1 ] || [ "$monitors" -gt 64 ]; then
  echo "make-certs.sh: --monitors must be an integer in [1, 64], got '$monitors'" >&2; exit 2
fi
if ! [[ "$days" =~ ^[0-9]+$ ]] || [ "$days" -lt 1 ]; then
  echo "make-certs.sh: --days must be a positive integer, got '$days'" >&2; exit 2
fi
case "$protection" in
  encrypt) metadata_kind=ENCRYPT data_kind=ENCRYPT ;;
  sign) metadata_kind=SIGN data_kind=SIGN ;;
  payload) metadata_kind=NONE data_kind=ENCRYPT ;;
  payload-sign) metadata_kind=NONE data_kind=SIGN ;;
  *) echo "make-certs.sh: --protection must be encrypt, sign, payload or payload-sign, got '$protection'" >&2; exit 2 ;;
esac
command -v openssl >/dev/null || { echo "make-certs.sh: openssl is not installed" >&2; exit 2; }
umask 077
mkdir -p "$out/ca"
cd "$out"

ca_conf="$out/ca/openssl.cnf"
cat >"$ca_conf" <<CNF
[ ca ]
default_ca = heliflex_ca
[ heliflex_ca ]
dir = $out/ca
database = \$dir/index.txt
certificate = \$dir/ca.pem
private_key = \$dir/ca.key
new_certs_dir = \$dir/issued
serial = \$dir/serial
default_md = sha256
policy = any
copy_extensions = none
unique_subject = no
[ any ]
commonName = supplied
organizationName = optional
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
CN = heliflex CA
O = heliflex
[ v3_ca ]
basicConstraints = critical, CA:true
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[ v3_identity ]
basicConstraints = CA:false
keyUsage = critical, digitalSignature, keyAgreement
CNF
rm -rf "$out/ca/issued" && mkdir -p "$out/ca/issued"
: >"$out/ca/index.txt"
echo 1000 >"$out/ca/serial"

openssl ecparam -name prime256v1 -genkey -noout -out ca/ca.key 2>/dev/null
openssl req -config "$ca_conf" -new -x509 -key ca/ca.key -sha256 -days $((days + 1)) \
  -extensions v3_ca -out ca/ca.pem
chmod 644 ca/ca.pem

# identity NAME [STARTDATE ENDDATE]: key + CA-signed certificate with subject CN=NAME, O=heliflex.
identity() {
  local id="$1"
  mkdir -p "$id"
  openssl ecparam -name prime256v1 -genkey -noout -out "$id/key.pem" 2>/dev/null
  openssl req -new -key "$id/key.pem" -subj "/CN=$id" -out "$id/req.csr"
  local dates=(-days "$days")
  [ $# -ge 3 ] && dates=(-startdate "$2" -enddate "$3")
  openssl ca -batch -config "$ca_conf" -extensions v3_identity -notext "${dates[@]}" \
    -in "$id/req.csr" -out "$id/cert.pem" 2>/dev/null
  rm -f "$id/req.csr"
  chmod 644 "$id/cert.pem"
}

topics_xml() {  # topics_xml NAME...: <topics> block
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>heliflex/$t</topic>"; done
  echo "          </topics>"
}

# permissions ID "PUBLISHED TOPICS" "SUBSCRIBED TOPICS": allow exactly these, deny the rest.
permissions() {
  local id="$1" pub="$2" sub="$3"
  local nb na
  nb="$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)"
  na="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="heliflex_$id">
      <subject_name>CN=$id</subject_name>
      <validity><not_before>$nb</not_before><not_after>$na</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
$(topics_xml $pub)
        </publish>
        <subscribe>
$(topics_xml $sub)
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } >"$id/permissions.xml"
  sign "$id/permissions.xml" "$id/permissions.p7s"
}

sign() {
  openssl smime -sign -in "$1" -text -out "$2" -signer ca/ca.pem -inkey ca/ca.key -outform SMIME
  chmod 644 "$2" "$1"
}

cat >governance.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$metadata_kind</metadata_protection_kind>
          <data_protection_kind>$data_kind</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign governance.xml governance.p7s

# Who writes and reads what: common/dds/heliflex/dds/topology.hpp (kTopology), as in the topic
# table of idl/README.md; tests/unit/topology_test.cpp fails when the three disagree.
readable_all="RunConfig ServiceStatus StepGrant PilotInput ControlInputs AirframeState RotorLoads RotorState BladeLoads batch/ControlInputs batch/AirframeState batch/RotorLoads batch/RotorState batch/BladeLoads TrimPoint TrimEvaluation TrimResult RunSummary"
identity supervisor
# ModelState: the services' parts of a checkpoint (--checkpoint-every-s), for the supervisor only;
# ResumeState: the parts of the checkpoint a run resumes from (--resume), back to the services.
permissions supervisor "RunConfig ServiceStatus StepGrant TrimPoint TrimResult RunSummary ResumeState" \
  "ServiceStatus AirframeState TrimEvaluation ModelState"
identity rotor
# StepInputRequest and repair/*: a lost step input asked for again (idl/README.md "Topics and QoS");
# batch/*: the recording batches of the topics each service writes, for the monitors.
permissions rotor "ServiceStatus RotorLoads RotorState BladeLoads batch/RotorLoads batch/RotorState batch/BladeLoads TrimEvaluation StepInputRequest repair/RotorLoads ModelState" \
  "RunConfig ServiceStatus StepGrant ControlInputs AirframeState TrimPoint TrimResult StepInputRequest repair/ControlInputs repair/AirframeState ResumeState"
identity airframe
permissions airframe "ServiceStatus AirframeState batch/AirframeState TrimEvaluation StepInputRequest repair/AirframeState ModelState" \
  "RunConfig ServiceStatus StepGrant ControlInputs RotorLoads TrimPoint TrimEvaluation TrimResult StepInputRequest repair/ControlInputs repair/RotorLoads ResumeState"
identity controls
# PilotInput: live controls; AirframeState and StepInputRequest out: the SCAS's rate feedback.
permissions controls "ServiceStatus ControlInputs batch/ControlInputs repair/ControlInputs StepInputRequest ModelState" \
  "RunConfig ServiceStatus StepGrant TrimResult StepInputRequest PilotInput AirframeState repair/AirframeState ResumeState"
# The pilot (heliflex-stick, a cockpit): writes PilotInput and nothing else of the run.
identity pilot
permissions pilot "PilotInput" "ServiceStatus"
# Monitors read everything and write only their own ServiceStatus (so that a supervisor started
# with --require-monitor can see them).
for i in $(seq 1 "$monitors"); do
  m=monitor; [ "$i" -gt 1 ] && m="monitor-$i"
  identity "$m"
  permissions "$m" "ServiceStatus" "$readable_all"
done

if [ "$test_ids" = 1 ]; then
  identity observer
  permissions observer "ServiceStatus" "$readable_all"
  identity expired 20200101000000Z 20200102000000Z
  permissions expired "ServiceStatus ControlInputs" "$readable_all"
  mkdir -p tampered
  cp rotor/key.pem rotor/permissions.p7s rotor/permissions.xml tampered/
  # Flip one byte inside the signature (the last bytes of the DER certificate).
  openssl x509 -in rotor/cert.pem -outform DER -out tampered/cert.der
  size=$(stat -c %s tampered/cert.der)
  byte=$(od -An -tu1 -j $((size - 5)) -N1 tampered/cert.der | tr -d ' ')
  printf "\\x$(printf %02x $((byte ^ 1)))" |
    dd of=tampered/cert.der bs=1 seek=$((size - 5)) conv=notrunc status=none
  openssl x509 -inform DER -in tampered/cert.der -out tampered/cert.pem
  rm -f tampered/cert.der
  # A stranger: a valid-looking identity from another CA.
  mkdir -p stranger
  openssl ecparam -name prime256v1 -genkey -noout -out stranger/ca.key 2>/dev/null
  openssl req -new -x509 -key stranger/ca.key -subj "/CN=other CA/O=elsewhere" -days "$days" -out stranger/ca.pem
  openssl ecparam -name prime256v1 -genkey -noout -out stranger/key.pem 2>/dev/null
  openssl req -new -key stranger/key.pem -subj "/CN=controls" -out stranger/req.csr
  openssl x509 -req -in stranger/req.csr -CA stranger/ca.pem -CAkey stranger/ca.key -CAcreateserial \
    -days "$days" -out stranger/cert.pem 2>/dev/null
  cp controls/permissions.p7s stranger/
  rm -f stranger/req.csr stranger/ca.srl
fi
echo "$out"
