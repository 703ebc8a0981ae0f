"""_compile.py - a model file made into a loaded descriptor: `aerolin compile` (the CLI's compiled-model cache), then dlopen.

The aerolin command is found as: the `aerolin` argument of aerolin.load(), $AEROLIN, the command installed
with this module (_install.py, relative to the package), then PATH. Each load copies the shared object out of
the cache (`aerolin compile -o`, atomic) into a private temporary directory, loads it and removes the copy at
once (the mapping stays): the cache may evict its entry at any time, and a private name also keeps dlopen
from handing back an object loaded earlier under the same path.
"""
import ctypes as C
import os
import shutil
import subprocess
import tempfile

from . import _structs as S
from ._lib import CompileError

COMMAND_ENV = "AEROLIN"


def find_command(explicit=None):
    """The aerolin executable's path, or None."""
    if explicit:
        return explicit
    if os.environ.get(COMMAND_ENV):
        return os.environ[COMMAND_ENV]
    try:
        from . import _install
        here = os.path.dirname(os.path.abspath(__file__))
        exe = os.path.normpath(os.path.join(here, _install.PACKAGE_TO_BINDIR, "aerolin"))
        if os.access(exe, os.X_OK):
            return exe
    except ImportError:
        pass
    return shutil.which("aerolin")


class LoadedObject:
    """A dlopen'ed model: .lib (keeps the object mapped), .descriptor (POINTER(aerolin_model)), .name,
    .unused_params (parameters no equation or output uses, as the generator found them)."""

    def __init__(self, lib, name, unused):
        self.lib = lib
        self.name = name
        self.unused_params = tuple(unused)
        try:
            self.descriptor = C.pointer(S.aerolin_model.in_dll(lib, name + "_model"))
        except ValueError:
            raise CompileError("the shared object has no symbol '%s_model' (is it an aerolin model named %s?)"
                               % (name, name)) from None


def _dlopen(path):
    try:
        return C.CDLL(path, mode=os.RTLD_LOCAL | os.RTLD_NOW)
    except OSError as e:
        raise CompileError("cannot load the compiled model %s: %s" % (path, e)) from None


def load_object(path, name=None):
    """A shared object made by `aerolin compile -o FILE` (or the generated C compiled by hand): the
    descriptor is NAME_model, NAME the file's stem unless given."""
    if name is None:
        name = os.path.basename(path).split(".")[0]
    return LoadedObject(_dlopen(os.path.abspath(path)), name, ())


def compile_model(model_path, exe=None, no_cache=False):
    """Runs `aerolin compile MODEL -o TMP --print name,unused` and loads the result. Returns
    (LoadedObject, the aerolin executable used). CompileError with the command's message on failure."""
    cmd = find_command(exe)
    if not cmd:
        raise CompileError("cannot find the aerolin command: pass aerolin=PATH, set $%s, or put it on PATH"
                           % COMMAND_ENV)
    tmp = tempfile.mkdtemp(prefix="aerolin-py-")
    try:
        so = os.path.join(tmp, "model.so")
        args = [cmd, "compile", os.fspath(model_path), "-o", so, "--print", "name,unused"]
        if no_cache:
            args.append("--no-cache")
        try:
            p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        except OSError as e:
            raise CompileError("cannot run the aerolin command %s: %s" % (cmd, e)) from None
        if p.returncode != 0:
            raise CompileError(p.stderr.strip() or "aerolin compile exited with status %d" % p.returncode)
        lines = p.stdout.split("\n")
        if len(lines) < 2 or not lines[0]:
            raise CompileError("unexpected output of aerolin compile: %r" % p.stdout)
        return LoadedObject(_dlopen(so), lines[0], lines[1].split()), cmd
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
