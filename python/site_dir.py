"""Prints where this interpreter looks for packages under the install prefix argv[1]: for
/usr/local on Debian, /usr/local/lib/python3.X/dist-packages (its posix_local scheme); for any
other prefix, <prefix>/lib/python3.X/site-packages (add it to PYTHONPATH)."""
import sys
import sysconfig

prefix = sys.argv[1].rstrip("/")
if prefix == "/usr/local" and "posix_local" in sysconfig.get_scheme_names():
    print(sysconfig.get_path("platlib", "posix_local", {"base": "/usr", "platbase": "/usr"}))
else:
    print(sysconfig.get_path("platlib", "posix_prefix", {"base": prefix, "platbase": prefix}))
