dircon_add_test(test_qp_known_answers test_qp_known_answers.cpp LIBS dircon_qp)
dircon_add_test(test_qp_bad_input test_qp_bad_input.cpp LIBS dircon_qp)
# Ipopt (through the project's NLP layer) is the oracle; the qp library itself does not depend on it.
dircon_add_test(test_qp_vs_ipopt test_qp_vs_ipopt.cpp LIBS dircon_qp dircon_transcription)
