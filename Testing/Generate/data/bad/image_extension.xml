<!-- expect 2 image_extension -->
<image_extension>.png</image_extension>
