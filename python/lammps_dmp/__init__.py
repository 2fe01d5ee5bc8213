"""lammps-dmp for Python: make every lammps-dmp style available in a ``lammps.lammps()`` instance.

Debian's python3-lammps drives the stock liblammps, which has neither the SPH styles nor a
``plugin`` command. ``load()`` loads the lammps-dmp plugin library into the process and
registers its styles (``atom_style sph``, the ``sph/*`` pair styles, ``fix sph``,
``fix sph/stationary``, the ``compute sph/*/atom`` computes, their ``meso`` aliases, and a
``plugin`` command) in one LAMMPS instance::

    import lammps, lammps_dmp
    lmp = lammps.lammps()
    lammps_dmp.load(lmp)
    lmp.command("atom_style sph")

Importing the module already loads the library (when it can be found): LAMMPS instances
created afterwards get the styles at construction and keep them across ``clear``, which
rebuilds LAMMPS' style registries. ``load()`` registers them explicitly, whatever the order;
for an instance created before the import, call it again after each ``clear``.

The library is, in this order: the ``library`` argument, the environment variable
``DMP_PLUGIN``, ``target/release/libdmpplugin.so`` of the source tree this module sits in,
or the installed ``/usr/lib/<multiarch>/lammps/plugins/libdmpplugin.so``.
"""
import ctypes
import os
import sysconfig

__all__ = ["load", "library_path", "PluginNotFound"]

# Debian's python3 knows its multiarch triplet (x86_64-linux-gnu, aarch64-linux-gnu, ...)
INSTALLED = os.path.join("/usr/lib", sysconfig.get_config_var("MULTIARCH") or "x86_64-linux-gnu",
                         "lammps", "plugins", "libdmpplugin.so")
_HERE = os.path.dirname(os.path.abspath(__file__))
IN_TREE = os.path.normpath(os.path.join(_HERE, "..", "..", "target", "release", "libdmpplugin.so"))


class PluginNotFound(FileNotFoundError):
    """The lammps-dmp plugin library does not exist where it was looked for."""


def library_path(library=None):
    """The plugin library ``load()`` would use (an absolute path); raises PluginNotFound."""
    if library is None:
        library = os.environ.get("DMP_PLUGIN") or None
    if library is not None:
        if not os.path.isfile(library):
            raise PluginNotFound("lammps-dmp plugin library not found: %s" % library)
        return os.path.abspath(library)
    for cand in (IN_TREE, INSTALLED):
        if os.path.isfile(cand):
            return cand
    raise PluginNotFound(
        "lammps-dmp plugin library not found (looked for $DMP_PLUGIN, %s and %s); "
        "build it with 'cargo build --release' or pass library=..." % (IN_TREE, INSTALLED))


_loaded = {}


def _library(path):
    if path not in _loaded:
        try:
            lib = ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
            register = lib.dmp_register
        except (OSError, AttributeError) as e:
            raise OSError("cannot load the lammps-dmp plugin %s: %s" % (path, e)) from e
        register.argtypes = [ctypes.c_void_p]
        register.restype = ctypes.c_int
        stderr = getattr(lib, "dmp_errors_to_stderr", None)
        if stderr is not None:
            stderr.argtypes = [ctypes.c_void_p]
            stderr.restype = ctypes.c_int
        _loaded[path] = lib
    return _loaded[path]


def _instance_handle(lmp):
    """The ``LAMMPS*`` of a ``lammps.lammps`` instance, or of the one a ``PyLammps`` or
    ``IPyLammps`` wraps (its ``.lmp``); TypeError for anything else (a bare address could
    point anywhere, and dereferencing it would crash the process)."""
    try:
        import lammps
    except ImportError as e:
        raise TypeError("lammps_dmp.load needs a lammps.lammps instance, but the lammps module cannot be "
                        "imported (%s): use Debian's /usr/bin/python3 with python3-lammps" % e) from e
    wrappers = tuple(c for c in (getattr(lammps, "PyLammps", None), getattr(lammps, "IPyLammps", None)) if c)
    inner = lmp.lmp if wrappers and isinstance(lmp, wrappers) else lmp
    if not isinstance(inner, lammps.lammps):
        raise TypeError("lammps_dmp.load expects a lammps.lammps instance (or a lammps.PyLammps or "
                        "lammps.IPyLammps, whose .lmp is used), got %s" % type(lmp).__name__)
    handle = inner.lmp
    if isinstance(handle, ctypes.c_void_p):
        handle = handle.value
    return handle


def load(lmp, library=None):
    """Register every lammps-dmp style in ``lmp``: a ``lammps.lammps`` instance, or a
    ``lammps.PyLammps``/``IPyLammps`` (its ``.lmp`` is used); TypeError for anything else.
    An instance created with ``-screen none`` gets a screen that passes LAMMPS' ERROR lines to
    stderr (and drops all other output), so that an error that ends the process is seen.
    Returns the number of registry entries made."""
    handle = _instance_handle(lmp)
    if not handle:
        raise ValueError("lammps_dmp.load: the LAMMPS instance is closed or was never opened")
    lib = _library(library_path(library))
    n = lib.dmp_register(ctypes.c_void_p(handle))
    if n <= 0:
        raise RuntimeError("lammps_dmp.load: dmp_register failed (%d)" % n)
    if getattr(lib, "dmp_errors_to_stderr", None) is not None:
        lib.dmp_errors_to_stderr(ctypes.c_void_p(handle))
    return n


def _versioned_library_fallback(cdll):
    """``cdll`` (ctypes' CDLL) that opens liblammps.so.0 when asked for the unversioned
    liblammps.so and that is not there."""
    def open_library(name, *args, **kwargs):
        try:
            return cdll(name, *args, **kwargs)
        except OSError:
            if name != "liblammps.so":
                raise
            return cdll("liblammps.so.0", *args, **kwargs)
    open_library.lammps_dmp_fallback = True
    return open_library


def _let_lammps_find_its_library():
    """Debian 12's python3-lammps opens the unversioned ``liblammps.so``, which only
    liblammps-dev ships (liblammps0 has ``liblammps.so.0``): on a machine with lammps and
    python3-lammps alone, ``lammps.lammps()`` fails with "liblammps.so: cannot open shared
    object file". Importing lammps_dmp first lets it fall back to ``liblammps.so.0``."""
    try:
        import lammps.core as core
    except Exception:  # no python3-lammps, or one that does not import: nothing to mend
        return
    cdll = getattr(core, "CDLL", None)
    if cdll is not None and not getattr(cdll, "lammps_dmp_fallback", False):
        core.CDLL = _versioned_library_fallback(cdll)


_let_lammps_find_its_library()

# Loaded before the first instance is created, the library stands in front of liblammps'
# LAMMPS::create() (whose PLT entry is bound lazily at first use), so that every instance
# registers the styles when it is created and again at `clear`. Without a library here,
# load() reports what is missing.
try:
    _library(library_path())
except (OSError, FileNotFoundError):
    pass
