<!-- expect 3 bean_axes -->
<family>coffee_bean</family>
<bean_axes>40 25</bean_axes>
