# Source me: `source env-star.sh` sets the paths STAR uses to find plugins, components and cfg.
_star_here="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export STAR_ROOT="${_star_here}"
export STAR_BUILD="${STAR_BUILD:-${STAR_ROOT}/build}"
export STAR_PLUGIN_PATH="${STAR_BUILD}/lib"
export STAR_CFG_PATH="${STAR_ROOT}/cfg:${STAR_ROOT}/urdf"
case ":${LD_LIBRARY_PATH:-}:" in
  *":${STAR_BUILD}/lib:"*) ;;
  *) export LD_LIBRARY_PATH="${STAR_BUILD}/lib${LD_LIBRARY_PATH:+:${LD_LIBRARY_PATH}}" ;;
esac
echo "STAR: STAR_ROOT=${STAR_ROOT} STAR_PLUGIN_PATH=${STAR_PLUGIN_PATH} STAR_CFG_PATH=${STAR_CFG_PATH}"
unset _star_here
