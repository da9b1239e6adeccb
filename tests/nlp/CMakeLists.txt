# The generic NLP layer (src/nlp) on its own: Ipopt's callbacks on terms that
# throw or give NaN.
dircon_add_test(test_nlp_ipopt_callbacks test_ipopt_callbacks.cpp LIBS dircon_nlp)
