#!/usr/bin/env bash
# make-dds-pki.sh — a DDS-Security deployment PKI for auvgrav with least-privilege permissions.
#
# Usage:
#   tools/make-dds-pki.sh [options] OUT
#
# Options:
#   --domains MIN-MAX   DDS domain ids the governance and permissions cover (default 0-0)
#   --days N            validity of new certificates and permission grants, days from now (default 365)
#   --org NAME          organisation in every subject (default "auvgrav")
#   --role ROLE         issue only this role (default: all of engine sensor nav monitor)
#   --dest DIR          with --role: write the role's folder there (default OUT/ROLE)
#   --cn NAME           with --role: certificate common name (default auvgrav-ROLE)
#   --not-before T      certificate start, openssl "YYYYMMDDHHMMSSZ" (default now); the permission grant
#                       starts then too (default an hour ago). Without --role it applies to every role and
#                       to CAs made by this run (a backdated PKI, for tests: a participant whose clock is
#                       behind still finds every certificate valid)
#   --not-after T       with --role: certificate end (default now + --days); renewals, tests (a certificate
#                       that has already expired: --not-before and --not-after both in the past)
#
# What it makes (openssl from Debian; ECDSA P-256, SHA-256):
#   OUT/ca/identity_ca.pem, identity_ca_key.pem        the identity CA: signs participant certificates
#   OUT/ca/permissions_ca.pem, permissions_ca_key.pem  the permissions CA: signs governance and permissions
#   OUT/ca/index.txt, serial, …                        the record of issued certificates (openssl ca)
#   OUT/governance.xml                                 the domain's rules (below), unsigned source
#   OUT/ROLE/  one folder per role, what `auvgrav … --security OUT/ROLE` reads, and the only thing that
#              goes on that role's computer:
#     identity_ca.pem, permissions_ca.pem   the two CA certificates (public)
#     cert.pem, key.pem                     this participant's certificate and private key (0600)
#     governance.p7s                        governance.xml signed (S/MIME) by the permissions CA
#     permissions.xml, permissions.p7s      this role's grant, and the same signed by the permissions CA
# The CA keys in OUT/ca never leave the machine that made the PKI. An existing OUT/ca is reused, so
# running the tool again (or with --role) adds or renews roles under the same CAs.
#
# Governance (every domain in --domains): no unauthenticated participants, join access control,
# discovery, liveliness and every RTPS message encrypted (AES-GCM), and on every topic read and write
# access control with metadata and data encrypted.
#
# Permissions (least privilege; topic names exactly as io/dds/include/auvgrav/io/dds/dds.hpp):
#   sensor   publishes rt/auvgrav/triax, rt/auvgrav/source_status
#   nav      publishes rt/auvgrav/nav, rt/auvgrav/source_status
#   engine   subscribes rt/auvgrav/triax, rt/auvgrav/nav, rt/auvgrav/source_status; publishes
#            rt/auvgrav/gravity, rt/auvgrav/status
#   monitor  subscribes rt/auvgrav/gravity
# Everything else is denied (<default>DENY</default>).
set -euo pipefail

domains=0-0
days=365
org=auvgrav
role=""
dest=""
cn=""
not_before=""
not_after=""
out=""
die() { echo "make-dds-pki.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --domains) domains=${2:?}; shift 2 ;;
    --days) days=${2:?}; shift 2 ;;
    --org) org=${2:?}; shift 2 ;;
    --role) role=${2:?}; shift 2 ;;
    --dest) dest=${2:?}; shift 2 ;;
    --cn) cn=${2:?}; shift 2 ;;
    --not-before) not_before=${2:?}; shift 2 ;;
    --not-after) not_after=${2:?}; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [ -z "$out" ] || die "one OUT folder only (got '$out' and '$1')"; out=$1; shift ;;
  esac
done
[ -n "$out" ] || die "usage: make-dds-pki.sh [options] OUT (see --help)"
[[ $domains =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains: '$domains' is not MIN-MAX"
dmin=${BASH_REMATCH[1]}; dmax=${BASH_REMATCH[2]}
{ [ "$dmin" -le "$dmax" ] && [ "$dmax" -le 232 ]; } || die "--domains: '$domains' must be within 0-232, MIN <= MAX"
[[ $days =~ ^[1-9][0-9]*$ ]] || die "--days: '$days' is not a positive whole number"
if [ -z "$role" ] && { [ -n "$dest" ] || [ -n "$cn" ] || [ -n "$not_after" ]; }; then
  die "--dest, --cn and --not-after need --role"
fi
for t in "$not_before" "$not_after"; do
  [ -z "$t" ] || [[ $t =~ ^[0-9]{14}Z$ ]] || die "'$t' is not YYYYMMDDHHMMSSZ"
done
case $role in
  ""|engine|sensor|nav|monitor) ;;
  *) die "--role: '$role' is not one of engine, sensor, nav, monitor" ;;
esac
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"

ca=$out/ca
mkdir -p "$ca"
umask 077

# openssl ca's configuration: the database of issued certificates lives in OUT/ca.
cat > "$ca/openssl.cnf" <<EOF
[ ca ]
default_ca = auvgrav_ca
[ auvgrav_ca ]
dir = $ca
database = \$dir/index.txt
new_certs_dir = \$dir/issued
serial = \$dir/serial
default_md = sha256
policy = policy_any
unique_subject = no
copy_extensions = none
[ policy_any ]
countryName = optional
organizationName = optional
commonName = supplied
[ ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[ participant ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF
mkdir -p "$ca/issued"
[ -f "$ca/index.txt" ] || : > "$ca/index.txt"
[ -f "$ca/serial" ] || echo 1000 > "$ca/serial"

make_ca() {  # make_ca NAME CN
  [ -f "$ca/$1.pem" ] && return 0
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca/${1}_key.pem"
  if [ -z "$not_before" ]; then
    openssl req -x509 -new -key "$ca/${1}_key.pem" -sha256 -days $((days * 10)) \
      -subj "/O=$org/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
      -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out "$ca/$1.pem"
  else
    # Backdated: OpenSSL 3.0's req -x509 has no start date, `openssl ca -selfsign` has (-startdate).
    openssl req -new -key "$ca/${1}_key.pem" -subj "/O=$org/CN=$2" -out "$ca/$1.csr"
    openssl ca -batch -notext -selfsign -config "$ca/openssl.cnf" -extensions ca_ext -keyfile "$ca/${1}_key.pem" \
      -startdate "$not_before" -days $((days * 10)) -in "$ca/$1.csr" -out "$ca/$1.pem" 2>/dev/null ||
      die "openssl ca could not make the backdated $1 (run it without 2>/dev/null in the script to see why)"
    rm -f "$ca/$1.csr"
  fi
  chmod 0644 "$ca/$1.pem"
}
make_ca identity_ca "$org identity CA"
make_ca permissions_ca "$org permissions CA"

# Permission grants are valid from an hour ago (clock skew between computers) or from --not-before,
# to now + --days. The dates are UTC.
utc() { date -u -d "@$1" +%Y-%m-%dT%H:%M:%S; }
now=$(date -u +%s)
grant_from=$(utc $((now - 3600)))
if [ -n "$not_before" ]; then
  nb=$not_before
  grant_from="${nb:0:4}-${nb:4:2}-${nb:6:2}T${nb:8:2}:${nb:10:2}:${nb:12:2}"
fi
grant_to=$(utc $((now + days * 86400)))

cat > "$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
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
chmod 0644 "$out/governance.xml"

topics_xml() {  # topics_xml TOPIC... → <topics>…</topics>
  printf '<topics>'
  for t in "$@"; do printf '<topic>%s</topic>' "$t"; done
  printf '</topics>'
}

issue() {  # issue ROLE DIR CN
  local r=$1 d=$2 name=$3 pub=() sub=()
  case $r in
    sensor) pub=(rt/auvgrav/triax rt/auvgrav/source_status) ;;
    nav) pub=(rt/auvgrav/nav rt/auvgrav/source_status) ;;
    engine) sub=(rt/auvgrav/triax rt/auvgrav/nav rt/auvgrav/source_status); pub=(rt/auvgrav/gravity rt/auvgrav/status) ;;
    monitor) sub=(rt/auvgrav/gravity) ;;
    *) die "--role: '$r' is not one of engine, sensor, nav, monitor" ;;
  esac
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
  openssl req -new -key "$d/key.pem" -subj "/C=DE/O=$org/CN=$name" -out "$d/cert.csr"
  local dates=(-days "$days")
  if [ -n "$not_before" ] || [ -n "$not_after" ]; then
    dates=()
    [ -z "$not_before" ] || dates+=(-startdate "$not_before")
    if [ -n "$not_after" ]; then dates+=(-enddate "$not_after"); else dates+=(-days "$days"); fi
  fi
  openssl ca -batch -notext -config "$ca/openssl.cnf" -extensions participant -cert "$ca/identity_ca.pem" \
    -keyfile "$ca/identity_ca_key.pem" "${dates[@]}" -in "$d/cert.csr" -out "$d/cert.pem" 2>/dev/null ||
    die "openssl ca could not issue the $r certificate (run it without 2>/dev/null in the script to see why)"
  rm -f "$d/cert.csr"
  cp "$ca/identity_ca.pem" "$ca/permissions_ca.pem" "$d/"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"auvgrav_$r\">"
    echo "      <subject_name>CN=$name, O=$org, C=DE</subject_name>"
    echo "      <validity><not_before>$grant_from</not_before><not_after>$grant_to</not_after></validity>"
    echo '      <allow_rule>'
    echo "        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"
    [ ${#pub[@]} -eq 0 ] || echo "        <publish>$(topics_xml "${pub[@]}")</publish>"
    [ ${#sub[@]} -eq 0 ] || echo "        <subscribe>$(topics_xml "${sub[@]}")</subscribe>"
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$d/permissions.xml"
  openssl smime -sign -text -in "$out/governance.xml" -out "$d/governance.p7s" \
    -signer "$ca/permissions_ca.pem" -inkey "$ca/permissions_ca_key.pem"
  openssl smime -sign -text -in "$d/permissions.xml" -out "$d/permissions.p7s" \
    -signer "$ca/permissions_ca.pem" -inkey "$ca/permissions_ca_key.pem"
  chmod 0644 "$d"/*.pem "$d"/*.p7s "$d"/*.xml
  chmod 0600 "$d/key.pem"
  echo "$r: $d (CN=$name, $(openssl x509 -in "$d/cert.pem" -noout -enddate))"
}

if [ -n "$role" ]; then
  issue "$role" "${dest:-$out/$role}" "${cn:-auvgrav-$role}"
else
  for r in engine sensor nav monitor; do issue "$r" "$out/$r" "auvgrav-$r"; done
fi
