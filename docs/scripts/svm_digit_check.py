"""Is the training set what bounds the digit detector? An RBF support-vector machine on the clean
8 x 8 images (no rendering, no noise), trained on the CNN's fit split (997 images) and on every
training image (1,197), tested on the 600 held-out images the targets carry (docs/perception.md).

    pip install -e '.[data]' && python docs/scripts/svm_digit_check.py
"""

import numpy as np
from sklearn.svm import SVC

from jaxclass.perception.digits import test_images, train_set

test = test_images()
test_x, test_y = test.reshape(len(test) * test.shape[1], -1), np.repeat(np.arange(10), test.shape[1])
for split in ("fit", "all"):
    x, y = train_set(split)
    wrong = int(np.sum(SVC(C=5).fit(x.reshape(len(x), -1), y).predict(test_x) != test_y))
    print(f"trained on {split} ({len(y)} images): {wrong} of {len(test_y)} held-out images misread "
          f"({100 * wrong / len(test_y):.2f}%)")
