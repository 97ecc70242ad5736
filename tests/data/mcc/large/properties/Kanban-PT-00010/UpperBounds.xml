<?xml version="1.0"?>
<property-set xmlns="http://mcc.lip6.fr/">
  <property>
    <id>Kanban-PT-00010-UpperBounds-00</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pout2</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-01</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>P3</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-02</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pm4</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-03</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>P2</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-04</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pout3</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-05</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pback4</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-06</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>P3</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-07</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pout3</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-08</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pout4</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-09</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pback2</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-10</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pm4</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-11</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>P3</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-12</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pback1</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-13</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>P4</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-14</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Pback1</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Kanban-PT-00010-UpperBounds-15</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>P2</place>
      </place-bound>
    </formula>
  </property>
</property-set>
