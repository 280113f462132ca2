contourd_test(protocol_test frames_test.cpp LIBS contourd_protocol)
contourd_test(egm_codec_test egm_codec_test.cpp LIBS contourd_protocol contourd_protocol_egm_pb)
# Its own executable: it replaces malloc and friends to count heap calls.
contourd_test(egm_codec_alloc_test egm_codec_alloc_test.cpp
  LIBS contourd_protocol contourd_protocol_egm_pb contourd_fakes)
