# Source me: `source env-star.sh` puts this source tree's build (build/, or $STAR_BUILD) in front
# of the paths STAR uses to find plugins, components, cfg files and libraries. Folders already on
# them (a project's own plugins and cfg) stay, behind it. An installed STAR has its own:
# PREFIX/share/star/env-star.sh.
_star_here="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export STAR_ROOT="${_star_here}"
export STAR_BUILD="${STAR_BUILD:-${STAR_ROOT}/build}"
_star_prepend() {  # VARIABLE FOLDER: FOLDER first on VARIABLE, unless it is there already
  eval "_star_old=\${$1:-}"
  case ":${_star_old}:" in
    *":$2:"*) ;;
    *) export "$1=$2${_star_old:+:${_star_old}}" ;;
  esac
}
_star_prepend STAR_CFG_PATH "${STAR_ROOT}/urdf"
_star_prepend STAR_CFG_PATH "${STAR_ROOT}/cfg"
_star_prepend STAR_PLUGIN_PATH "${STAR_BUILD}/lib"
_star_prepend LD_LIBRARY_PATH "${STAR_BUILD}/lib"
echo "STAR: STAR_ROOT=${STAR_ROOT} STAR_PLUGIN_PATH=${STAR_PLUGIN_PATH} STAR_CFG_PATH=${STAR_CFG_PATH}"
unset -f _star_prepend
unset _star_here _star_old
