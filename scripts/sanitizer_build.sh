# Sourced by scripts/test_sanitizers.sh and scripts/fuzz.sh: configures a sanitizer build folder
# from its initial cache in cmake/ (clang; installed here when missing, as Debian's package).
#   sanitizer_configure DIR CACHE_FILE
sanitizer_configure() {
  local dir=$1 cache=$2
  if ! command -v clang++ >/dev/null; then
    local sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends clang
  fi
  mkdir -p "$dir"
  cmake -C "$cache" -S . -B "$dir" >"$dir/configure.log" 2>&1 || {
    cat "$dir/configure.log"
    return 1
  }
}
