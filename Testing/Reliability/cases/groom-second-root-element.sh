# A second root element after <groom> was ignored.
expect="g.xml:9: a second root element <groom> (line 1 opened <groom>; a groom file has one root element)"
setup() { make_segmentations && groom_file && printf '<groom><output_dir>other</output_dir></groom>\n' >> g.xml; }
run_case() { "$BIN/pssm-groom" g.xml --validate; }
