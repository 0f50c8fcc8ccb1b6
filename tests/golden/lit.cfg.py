# lit configuration of polyc's golden dump tests: each *.test has RUN: lines over %polyc and
# FileCheck, the way LLVM pins behaviour with readable text diffs.
import os
import sys
import lit.formats

config.name = "polyc-golden"
config.test_format = lit.formats.ShTest(execute_external=True)
config.suffixes = [".test"]
config.test_source_root = os.path.dirname(__file__)
config.test_exec_root = os.path.join(config.polyc_binary_root, "tests", "golden")
config.excludes = ["Inputs", "lit.cfg.py", "lit.site.cfg.py.in"]

bin_root = config.polyc_binary_root
config.substitutions.append(("%polyc", os.path.join(bin_root, "tools", "polyc", "polyc")))
config.substitutions.append(("%polyflare", os.path.join(bin_root, "tools", "polyflare", "polyflare")))
# The plain-C example host (tests/codegen/examples): loads a .so knowing only polyc.h.
config.substitutions.append(("%dlopen_host", os.path.join(bin_root, "tests", "codegen", "examples", "example_dlopen_host")))
config.substitutions.append(("%lenses", os.path.join(config.polyc_source_root, "lenses")))
config.substitutions.append(("%inputs", os.path.join(config.test_source_root, "Inputs")))
config.substitutions.append(("FileCheck", config.filecheck))
config.substitutions.append(("%not", "%s %s" % (sys.executable, os.path.join(config.test_source_root, "not.py"))))
config.environment["POCL_CACHE_DIR"] = os.path.join(config.test_exec_root, "pocl-cache")
