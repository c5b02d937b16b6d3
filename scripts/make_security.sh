#!/usr/bin/env bash
# Test PKI and signed DDS-Security documents for v2vlp (Fast DDS builtin plugins: PKI-DH,
# Access-Permissions, AES-GCM-GMAC), made with openssl. See --help.
set -euo pipefail

usage() {
  cat <<'EOF'
scripts/make_security.sh OUT_DIR [--vehicles N] [NAME...] [--subscribe-only NAME]...
                         [--domains MIN-MAX] [--days D]

Writes a test CA, one identity per participant and the signed governance and permissions
documents that v2vlp's --security OUT_DIR --identity NAME (and participants::SecurityFiles)
read:

  OUT_DIR/ca_cert.pem              identity CA and permissions CA (every participant trusts it)
  OUT_DIR/ca_key.pem               its private key: keep it off the vehicles
  OUT_DIR/governance.xml           domain rule and topic rules (the signed copy is what counts)
  OUT_DIR/governance.smime         ... signed by the CA
  OUT_DIR/NAME/cert.pem, key.pem   the participant's identity (ECDSA prime256v1), subject CN=NAME
  OUT_DIR/NAME/permissions.xml     its grant
  OUT_DIR/NAME/permissions.smime   ... signed by the CA

Participants:
  --vehicles N           vehicle1 .. vehicleN
  NAME...                participants by name (letters, digits, '_', '-', '.')
  --subscribe-only NAME  NAME may subscribe to v2vlp/* but publish nothing (repeatable; NAME is
                         added to the participants if not named otherwise)
Every other participant may publish and subscribe v2vlp/*.

Options:
  --domains MIN-MAX      the DDS domains governed and granted (default 0-232, every v2vlp domain)
  --days D               validity of new certificates and of the grants (default 3650); the
                         grants start a day before now
  -h, --help             this help

Governance: no unauthenticated participants, join access control, discovery, liveliness and
whole RTPS messages encrypted; the v2vlp/* topics with read and write access control, their
data and submessages (metadata) encrypted (AES-GCM).

Re-running is safe: an existing CA, key or certificate is kept (a certificate the CA did not
sign is an error), the governance and every named participant's permissions are signed anew.
A test PKI: for production, keep the CA key offline and sign with your own tooling.
EOF
}

die() { echo "make_security.sh: $*" >&2; exit 2; }

command -v openssl >/dev/null 2>&1 || die "openssl not found (Debian: apt-get install openssl)"

out="" vehicles=0 days=3650 domains="0-232"
names=() subscribe_only=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --vehicles) [ $# -ge 2 ] || die "--vehicles needs a number"; vehicles="$2"; shift 2 ;;
    --vehicles=*) vehicles="${1#*=}"; shift ;;
    --subscribe-only) [ $# -ge 2 ] || die "--subscribe-only needs a name"; subscribe_only+=("$2"); shift 2 ;;
    --subscribe-only=*) subscribe_only+=("${1#*=}"); shift ;;
    --domains) [ $# -ge 2 ] || die "--domains needs MIN-MAX"; domains="$2"; shift 2 ;;
    --domains=*) domains="${1#*=}"; shift ;;
    --days) [ $# -ge 2 ] || die "--days needs a number"; days="$2"; shift 2 ;;
    --days=*) days="${1#*=}"; shift ;;
    --) shift; names+=("$@"); break ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) if [ -z "$out" ]; then out="$1"; else names+=("$1"); fi; shift ;;
  esac
done
[ -n "$out" ] || { usage >&2; die "no OUT_DIR"; }
[[ "$vehicles" =~ ^[0-9]+$ ]] || die "--vehicles: '$vehicles' is not a number"
[[ "$days" =~ ^[1-9][0-9]*$ ]] || die "--days: '$days' is not a positive number"
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains: '$domains' is not MIN-MAX"
domain_min="${BASH_REMATCH[1]}" domain_max="${BASH_REMATCH[2]}"
[ "$domain_min" -le "$domain_max" ] && [ "$domain_max" -le 232 ] ||
  die "--domains: '$domains' must satisfy MIN <= MAX <= 232"

for ((i = 1; i <= vehicles; ++i)); do names+=("vehicle$i"); done
names+=("${subscribe_only[@]+"${subscribe_only[@]}"}")
[ ${#names[@]} -gt 0 ] || die "no participants: give --vehicles N or names (see --help)"
# Distinct, valid names (a name is a directory and a certificate's CN).
declare -A seen=()
unique=()
for n in "${names[@]}"; do
  [[ "$n" =~ ^[A-Za-z0-9][A-Za-z0-9_.-]*$ ]] || die "participant name '$n': letters, digits, '_', '-', '.' only"
  [ -n "${seen[$n]+x}" ] || { seen[$n]=1; unique+=("$n"); }
done
declare -A read_only=()
for n in "${subscribe_only[@]+"${subscribe_only[@]}"}"; do read_only[$n]=1; done

mkdir -p "$out" || die "cannot create $out"
out="$(cd "$out" && pwd)"
ca_cert="$out/ca_cert.pem" ca_key="$out/ca_key.pem"
umask 077  # private keys readable by their owner only
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
ssl() {  # openssl, quiet unless it fails
  if ! openssl "$@" >"$tmp/ssl.log" 2>&1; then
    cat "$tmp/ssl.log" >&2
    die "openssl $1 failed (above)"
  fi
}

# --- CA (self-signed, ECDSA P-256 with SHA-256, as Fast DDS's examples) -----------------------
if [ -e "$ca_cert" ] || [ -e "$ca_key" ]; then
  [ -f "$ca_cert" ] && [ -f "$ca_key" ] || die "$out has only one of ca_cert.pem and ca_key.pem: remove it or restore the other"
  # The pair must belong together: the same public key.
  [ "$(openssl x509 -in "$ca_cert" -noout -pubkey 2>/dev/null)" = "$(openssl pkey -in "$ca_key" -pubout 2>/dev/null)" ] ||
    die "$ca_key is not the key of $ca_cert"
  echo "make_security.sh: keeping the CA in $ca_cert" >&2
else
  ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$ca_key"
  ssl req -x509 -new -key "$ca_key" -sha256 -days "$days" -subj "/O=v2vlp test/CN=v2vlp test CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out "$ca_cert"
  chmod 644 "$ca_cert"
  echo "make_security.sh: new CA $ca_cert" >&2
fi

sign() {  # sign XML_FILE OUT_FILE: S/MIME, clear text, signed by the CA (the permissions CA)
  ssl smime -sign -text -in "$1" -out "$2" -signer "$ca_cert" -inkey "$ca_key"
  chmod 644 "$2"
}

# --- governance ------------------------------------------------------------------------------
cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- v2vlp DDS-Security governance (written by scripts/make_security.sh; the signed
     governance.smime is what the participants read). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>v2vlp/*</topic_expression>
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
chmod 644 "$out/governance.xml"
sign "$out/governance.xml" "$out/governance.smime"

# --- participants ----------------------------------------------------------------------------
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
for name in "${unique[@]}"; do
  dir="$out/$name"
  mkdir -p "$dir"
  chmod 755 "$dir"
  cert="$dir/cert.pem" key="$dir/key.pem"
  if [ -e "$cert" ] || [ -e "$key" ]; then
    [ -f "$cert" ] && [ -f "$key" ] || die "$dir has only one of cert.pem and key.pem: remove it or restore the other"
    openssl verify -CAfile "$ca_cert" "$cert" >/dev/null 2>&1 ||
      die "$cert was not signed by $ca_cert (or has expired): remove $dir to issue a new one"
    [ "$(openssl x509 -in "$cert" -noout -pubkey 2>/dev/null)" = "$(openssl pkey -in "$key" -pubout 2>/dev/null)" ] ||
      die "$key is not the key of $cert"
  else
    ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$key"
    ssl req -new -key "$key" -sha256 -subj "/O=v2vlp/CN=$name" -out "$tmp/$name.csr"
    printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$tmp/ext.cnf"
    ssl x509 -req -in "$tmp/$name.csr" -CA "$ca_cert" -CAkey "$ca_key" -CAcreateserial \
      -CAserial "$out/ca_cert.srl" -sha256 -days "$days" -extfile "$tmp/ext.cnf" -out "$cert"
    chmod 644 "$cert"
  fi
  # The grant's subject is the certificate's, as Fast DDS compares them (RFC 2253).
  subject="$(openssl x509 -in "$cert" -noout -subject -nameopt RFC2253)"
  subject="${subject#subject=}"
  if [ -n "${read_only[$name]+x}" ]; then
    publish=""
    what="subscribe only"
  else
    publish="        <publish>
          <topics><topic>v2vlp/*</topic></topics>
        </publish>
"
    what="publish and subscribe"
  fi
  cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- v2vlp DDS-Security permissions of $name: $what v2vlp/* (written by
     scripts/make_security.sh; the signed permissions.smime is what the participant reads). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${name}_permissions">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
        </domains>
${publish}        <subscribe>
          <topics><topic>v2vlp/*</topic></topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  chmod 644 "$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.smime"
  echo "make_security.sh: $name ($what): $dir" >&2
done
