"""spurdyn._lib — finds and loads libspurdyn with ctypes and declares the
functions of spurdyn/embed.h (the only C interface the module uses: strings
and arrays in, a JSON text and double columns out, so no C structure is
mirrored here).

Where the library comes from, first found wins:
  1. $SPURDYN_LIBRARY, a path to libspurdyn.so.N (nothing else is tried);
  2. the build tree the module was copied into (build/python/spurdyn);
  3. an installed module (<prefix>/lib/python3/dist-packages/spurdyn):
     <prefix>/<CMAKE_INSTALL_LIBDIR>, <prefix>/lib, <prefix>/lib/<multiarch>;
  4. the dynamic loader's own search (ldconfig, LD_LIBRARY_PATH).
"""
import ctypes
import glob
import os

try:
    from . import _location
except ImportError:  # the source tree, not a configured copy
    _location = None

VERSION = getattr(_location, "VERSION", None)
_SONAME = getattr(_location, "SONAME", "libspurdyn.so.0.2")


def _candidates():
    env = os.environ.get("SPURDYN_LIBRARY")
    if env:
        return [env]
    found = []
    if _location is not None and _location.BUILD_LIBRARY:
        found.append(_location.BUILD_LIBRARY)
    here = os.path.dirname(os.path.abspath(__file__))
    if _location is not None and _location.PREFIX_FROM_MODULE:
        prefix = os.path.normpath(os.path.join(here, _location.PREFIX_FROM_MODULE))
        libdir = _location.INSTALL_LIBDIR
        dirs = [libdir if os.path.isabs(libdir) else os.path.join(prefix, libdir), os.path.join(prefix, "lib")]
        dirs += sorted(glob.glob(os.path.join(prefix, "lib", "*-linux-*")))
        found += [os.path.join(d, _SONAME) for d in dirs]
    found.append(_SONAME)
    return found


def _load():
    tried = []
    for path in _candidates():
        if os.sep in path and not os.path.exists(path):
            tried.append(path + " (missing)")
            continue
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
    raise ImportError("spurdyn: cannot load the C library; tried: " + "; ".join(tried) +
                      " (set SPURDYN_LIBRARY to the path of " + _SONAME + ")")


lib, path = _load()

_p = ctypes.c_void_p
_s = ctypes.c_char_p
_n = ctypes.c_size_t
_i = ctypes.c_int
_out = ctypes.POINTER(ctypes.c_void_p)


def _declare(name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)


_declare("sd_embed_config", _p, _s, ctypes.POINTER(_s), _n, _s, _n)
_declare("sd_config_free", None, _p)
_declare("sd_embed_info", _i, _p, _out, _s, _n)
_declare("sd_embed_simulate", _i, _p, _out, _s, _n)
_declare("sd_embed_sweep", _i, _p, _s, ctypes.POINTER(ctypes.c_double), _n, _s, _s, _i, _i, _out, _s, _n)
_declare("sd_embed_lyapunov", _i, _p, _s, _i, _out, _s, _n)
_d = ctypes.c_double
_l = ctypes.c_long
_declare("sd_embed_continue", _i, _p, _s, _d, _d, _i, _s, _d, _d, _l, _i, _i, _d, _l, _d, _out, _s, _n)
_declare("sd_embed_result_free", None, _p)
_declare("sd_embed_json", _s, _p)
_declare("sd_embed_ntables", _n, _p)
_declare("sd_embed_table_name", _s, _p, _n)
_declare("sd_embed_table_rows", _n, _p, _n)
_declare("sd_embed_table_ncols", _n, _p, _n)
_declare("sd_embed_column_name", _s, _p, _n, _n)
_declare("sd_embed_column_levels", _s, _p, _n, _n)
_declare("sd_embed_column", ctypes.POINTER(ctypes.c_double), _p, _n, _n)

# Return codes of spurdyn/embed.h.
OK, ERR_NOMEM, ERR_INPUT, ERR_NUMERICAL = 0, -1, -9, -11  # spurdyn/status.h: SD_OK, SD_ERR_NOMEM, SD_ERR_INPUT, SD_ERR_FAULT
