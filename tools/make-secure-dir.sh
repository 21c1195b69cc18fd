#!/usr/bin/env bash
# Makes a DDS-Security folder for `--secure DIR` (bcnav-sim, bcnav-controller, bcnav-record,
# bcnav-replay, bcnav-topic, bcnav-experiment): a test CA, one identity per role, and the signed
# governance and permissions documents Fast DDS's built-in plugins read (PKI-DH authentication,
# Access-Permissions access control, AES-GCM-GMAC encryption). It exists so that the secure
# wire can be run and tested without committing a single key: every run makes fresh ones.
#
#   tools/make-secure-dir.sh DIR [--bin BIN_DIR] [--days N]
#
# Needs openssl, and bcnav-topic (from --bin, $BCNAV_BIN_DIR, PATH or build/bin), whose
# `bcnav-topic roles` prints what each identity may publish and subscribe to: the permissions
# are generated from the one list in idl/wire/endpoints.hpp (security_roles), never by hand.
#
# DIR (created; existing files are replaced), the layout idl/wire/participant.cpp reads:
#   ca_cert.pem                 the identity CA, also the permissions CA (ECDSA P-256)
#   ca_key.pem                  its private key (only needed to sign again)
#   <id>_cert.pem, <id>_key.pem the identity of <id> = sim, controller, recorder, inspector,
#                               subject CN=bcnav-<id>, signed by the CA
#   governance.xml / .p7s       every bcnav/* topic: authenticated participants only, RTPS,
#                               discovery, liveliness and data encrypted, read and write access
#                               controlled; domains 0..232
#   permissions_<id>.xml / .p7s what <id> may publish and subscribe to, default DENY
# The .p7s files are the XML signed by the CA as S/MIME (openssl smime -sign), as Fast DDS
# expects.
#
# What a real deployment replaces: the CA is a real one, kept offline (or in an HSM), never
# beside the identities, and separate identity and permissions CAs; each private key is made
# on the machine that uses it (or lives in a PKCS#11 token), only its certificate signing
# request travels, and each machine gets only its own key; the validity is short and renewed,
# with a revocation list (identity_crl); subjects name real machines or operators; the domain
# range is the deployment's domain only; and the inspection identity is handed out per person.
# Nothing in DIR is meant to be committed.
set -euo pipefail

usage() { sed -n '8,8p' "$0" | sed 's/^# \{0,1\}//'; }
dir=""
bin="${BCNAV_BIN_DIR:-}"
days=30
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="${2:?--bin needs a folder}"; shift 2 ;;
    --days) days="${2:?--days needs a number}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "make-secure-dir: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) [ -z "$dir" ] || { echo "make-secure-dir: one DIR only" >&2; exit 2; }; dir="$1"; shift ;;
  esac
done
[ -n "$dir" ] || { usage >&2; exit 2; }
case "$days" in ''|*[!0-9]*) echo "make-secure-dir: --days must be a number" >&2; exit 2 ;; esac
command -v openssl >/dev/null || { echo "make-secure-dir: openssl not found (tools/setup.sh installs it)" >&2; exit 1; }

topic_tool=""
if [ -n "$bin" ]; then
  topic_tool="$bin/bcnav-topic"
elif command -v bcnav-topic >/dev/null; then
  topic_tool="$(command -v bcnav-topic)"
else
  topic_tool="$(cd "$(dirname "$0")/.." && pwd)/build/bin/bcnav-topic"
fi
[ -x "$topic_tool" ] || { echo "make-secure-dir: $topic_tool not found (build bcnav-topic, or --bin DIR)" >&2; exit 1; }
roles="$("$topic_tool" roles)" || { echo "make-secure-dir: $topic_tool roles failed" >&2; exit 1; }
identities="$(printf '%s\n' "$roles" | awk '{print $1}' | uniq)"
[ -n "$identities" ] || { echo "make-secure-dir: $topic_tool roles printed no identity" >&2; exit 1; }

mkdir -p "$dir"
cd "$dir"
umask 077  # the keys are readable by their owner only
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The CA: ECDSA P-256, self-signed. It signs the governance and permissions documents too
# (S/MIME), and OpenSSL's S/MIME verification, which Fast DDS uses, refuses a signer without
# digitalSignature ("unsuitable certificate purpose").
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out ca_key.pem 2>/dev/null
openssl req -x509 -new -key ca_key.pem -sha256 -days "$days" -subj "/O=bcnav/CN=bcnav test CA" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
  -out ca_cert.pem

# One identity per role, signed by the CA.
for id in $identities; do
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "${id}_key.pem" 2>/dev/null
  openssl req -new -key "${id}_key.pem" -subj "/CN=bcnav-${id}" -out "$tmp/${id}.csr"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$tmp/ext"
  openssl x509 -req -in "$tmp/${id}.csr" -CA ca_cert.pem -CAkey ca_key.pem -sha256 \
    -days "$days" -set_serial "0x$(openssl rand -hex 8)" -extfile "$tmp/ext" \
    -out "${id}_cert.pem" 2>/dev/null
done

domains='<domains><id_range><min>0</min><max>232</max></id_range></domains>'
cat > governance.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tools/make-secure-dir.sh: every bcnav topic protected, nobody unauthenticated. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>bcnav/*</topic_expression>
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

not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+${days} days" +%Y-%m-%dT%H:%M:%S)"
topics_of() {  # identity, publish|subscribe -> <topic> elements
  printf '%s\n' "$roles" | awk -v id="$1" -v what="$2" \
    '$1 == id && $2 == what { printf "            <topic>%s</topic>\n", $3 }'
}
for id in $identities; do
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<!-- Made by tools/make-secure-dir.sh from \`bcnav-topic roles\`: identity ${id}. -->"
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"bcnav_${id}\">"
    echo "      <subject_name>CN=bcnav-${id}</subject_name>"
    echo "      <validity><not_before>${not_before}</not_before><not_after>${not_after}</not_after></validity>"
    echo '      <allow_rule>'
    echo "        $domains"
    for what in publish subscribe; do
      list="$(topics_of "$id" "$what")"
      if [ -n "$list" ]; then
        echo "        <${what}>"
        echo '          <topics>'
        printf '%s\n' "$list"
        echo '          </topics>'
        echo "        </${what}>"
      fi
    done
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "permissions_${id}.xml"
done

sign() {  # and check the signature as Fast DDS will
  openssl smime -sign -in "$1" -text -out "$2" -signer ca_cert.pem -inkey ca_key.pem
  openssl smime -verify -in "$2" -CAfile ca_cert.pem -out /dev/null 2>/dev/null ||
    { echo "make-secure-dir: the signature of $2 does not verify" >&2; exit 1; }
}
sign governance.xml governance.p7s
for id in $identities; do sign "permissions_${id}.xml" "permissions_${id}.p7s"; done
chmod 644 ca_cert.pem ./*_cert.pem ./*.xml ./*.p7s
echo "make-secure-dir: $(pwd): CA, identities $(echo $identities), governance and permissions"
