#!/usr/bin/env python3
"""Replaces the section between `<!-- NAME:begin` and `<!-- NAME:end -->` of a Markdown file with
the contents of SECTION_FILE (which carries both markers), or appends it when the file has none.
The file is replaced atomically (written beside it, then renamed).
Usage: scripts/replace-doc-section.py NAME SECTION_FILE DOC_FILE
"""
import os
import re
import sys

if len(sys.argv) != 4:
    sys.exit(__doc__.strip().splitlines()[-1])
name, section_file, doc_file = sys.argv[1:]
sec = open(section_file).read()
doc = open(doc_file).read()
pat = re.compile(r"<!-- " + re.escape(name) + r":begin.*?<!-- " + re.escape(name) + r":end -->\n", re.S)
doc = pat.sub(lambda m: sec, doc) if pat.search(doc) else doc.rstrip("\n") + "\n\n" + sec
tmp = doc_file + ".tmp"
with open(tmp, "w") as f:
    f.write(doc)
os.replace(tmp, doc_file)
