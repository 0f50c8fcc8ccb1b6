# Turns the glass catalog CSVs into one C++ source (raw strings, one per maker, in the lookup's
# preference order), so the library needs no data files at run time. Invoked by
# frontend/CMakeLists.txt: cmake -DMAKERS=SCHOTT|OHARA -DINS=a.csv|b.csv -DOUT=cpp -P this.
string(REPLACE "|" ";" MAKERS "${MAKERS}")
string(REPLACE "|" ";" INS "${INS}")
set(POLYC_BODY "")
set(POLYC_TABLE "")
list(LENGTH MAKERS POLYC_COUNT)
math(EXPR POLYC_LAST "${POLYC_COUNT} - 1")
foreach(i RANGE ${POLYC_LAST})
  list(GET MAKERS ${i} POLYC_MAKER)
  list(GET INS ${i} POLYC_IN)
  file(READ ${POLYC_IN} POLYC_CSV)
  string(APPEND POLYC_BODY "const char* const kCsv${i} = R\"polyc_csv(${POLYC_CSV})polyc_csv\";\n")
  string(APPEND POLYC_TABLE "  {\"${POLYC_MAKER}\", kCsv${i}},\n")
endforeach()
file(WRITE ${OUT}.tmp "// Generated from lenses/glass/*.csv by frontend/embed_glass.cmake. Do not edit.\n"
  "namespace polyc::frontend {\nstruct EmbeddedGlassCatalog { const char* maker; const char* csv; };\n"
  "extern const EmbeddedGlassCatalog kEmbeddedGlassCatalogs[];\nextern const int kEmbeddedGlassCatalogCount;\n"
  "namespace {\n${POLYC_BODY}}\n"
  "const EmbeddedGlassCatalog kEmbeddedGlassCatalogs[] = {\n${POLYC_TABLE}};\n"
  "const int kEmbeddedGlassCatalogCount = ${POLYC_COUNT};\n}\n")
file(RENAME ${OUT}.tmp ${OUT})
