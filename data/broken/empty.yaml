# Broken model: nothing but comments.
# expect: the file is empty
